add_library(quadsim_planner_optimize cost_terms.cpp safety_zero_points.cpp bspline_optimizer.cpp
            time_reallocation.cpp ego_optimizer.cpp esdf_optimizer.cpp)
target_include_directories(quadsim_planner_optimize PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/quadsim>)
target_link_libraries(quadsim_planner_optimize PUBLIC Eigen3::Eigen quadsim_planner_trajectory quadsim_lbfgspp)
set_target_properties(quadsim_planner_optimize PROPERTIES EXPORT_NAME planner_optimize)
