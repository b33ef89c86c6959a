# The planning library: never MuJoCo, GL, FFmpeg, sim/ or render/ (DESIGN.md).
add_subdirectory(map)
add_subdirectory(search)
add_subdirectory(trajectory)
add_subdirectory(optimize)
add_subdirectory(manager)

# the whole planning library as one target: quadsim::planner (also when installed)
add_library(quadsim_planner INTERFACE)
target_link_libraries(quadsim_planner INTERFACE quadsim_planner_manager quadsim_planner_search
                      quadsim_planner_optimize quadsim_planner_trajectory quadsim_planner_map)
set_target_properties(quadsim_planner PROPERTIES EXPORT_NAME planner)
add_library(quadsim::planner ALIAS quadsim_planner)
