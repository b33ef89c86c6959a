add_library(quadsim_worlds world.cpp yaml_util.cpp loader.cpp forest.cpp mjcf.cpp clearance.cpp sdf.cpp)
target_include_directories(quadsim_worlds PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(quadsim_worlds PUBLIC Eigen3::Eigen yaml-cpp PRIVATE fcl)
