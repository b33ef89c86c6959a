add_library(quadsim_planner_map raycast.cpp voxel_map.cpp esdf.cpp)
target_include_directories(quadsim_planner_map PUBLIC ${PROJECT_SOURCE_DIR})
find_package(Threads REQUIRED)
target_link_libraries(quadsim_planner_map PUBLIC Eigen3::Eigen Threads::Threads)
