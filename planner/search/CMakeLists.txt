add_library(quadsim_planner_search grid.cpp arena.cpp astar.cpp jps.cpp front_end.cpp obstacle_table.cpp mjps.cpp path_postprocess.cpp
            movingai.cpp)
target_include_directories(quadsim_planner_search PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/quadsim>)
target_link_libraries(quadsim_planner_search PUBLIC Eigen3::Eigen quadsim_planner_map)
set_target_properties(quadsim_planner_search PROPERTIES EXPORT_NAME planner_search)
