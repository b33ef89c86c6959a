add_library(quadsim_planner_optimize cost_terms.cpp safety_zero_points.cpp bspline_optimizer.cpp
            time_reallocation.cpp ego_optimizer.cpp esdf_optimizer.cpp)
target_include_directories(quadsim_planner_optimize PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(quadsim_planner_optimize PUBLIC Eigen3::Eigen quadsim_planner_trajectory)
