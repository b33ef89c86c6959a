add_library(quadsim_planner_map raycast.cpp voxel_map.cpp esdf.cpp)
target_include_directories(quadsim_planner_map PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/quadsim>)
target_link_libraries(quadsim_planner_map PUBLIC Eigen3::Eigen Threads::Threads)
set_target_properties(quadsim_planner_map PROPERTIES EXPORT_NAME planner_map)
