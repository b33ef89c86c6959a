add_library(quadsim_planner_manager planner.cpp mjps_planner.cpp ego_planner.cpp esdf_planner.cpp
            trajectory_manager.cpp)
target_include_directories(quadsim_planner_manager PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(quadsim_planner_manager PUBLIC Eigen3::Eigen quadsim_planner_search
                      quadsim_planner_optimize quadsim_planner_trajectory quadsim_planner_map)
