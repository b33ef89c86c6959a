add_library(quadsim_planner_trajectory uniform_bspline.cpp min_snap.cpp)
target_include_directories(quadsim_planner_trajectory PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/quadsim>)
target_link_libraries(quadsim_planner_trajectory PUBLIC Eigen3::Eigen)
set_target_properties(quadsim_planner_trajectory PROPERTIES EXPORT_NAME planner_trajectory)
