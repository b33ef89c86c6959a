add_library(quadsim_planner_manager planner.cpp map_view.cpp mjps_planner.cpp ego_planner.cpp esdf_planner.cpp
            trajectory_manager.cpp voxel_map_view.cpp)
target_include_directories(quadsim_planner_manager PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/quadsim>)
target_link_libraries(quadsim_planner_manager PUBLIC Eigen3::Eigen quadsim_planner_search
                      quadsim_planner_optimize quadsim_planner_trajectory quadsim_planner_map)
set_target_properties(quadsim_planner_manager PROPERTIES EXPORT_NAME planner_manager)
