# the commit the build is made from (sourceCommit()), refreshed at every build
set(QUADSIM_COMMIT_CPP ${CMAKE_CURRENT_BINARY_DIR}/build_commit.cpp)
add_custom_target(quadsim_build_commit
                  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${QUADSIM_COMMIT_CPP}
                          -P ${PROJECT_SOURCE_DIR}/cmake/build_commit.cmake
                  BYPRODUCTS ${QUADSIM_COMMIT_CPP}
                  COMMENT "the commit of this build")
add_library(quadsim_sim ${QUADSIM_COMMIT_CPP} cli_args.cpp faults.cpp child_jobs.cpp progress.cpp sweep.cpp tables.cpp config.cpp reference.cpp mujoco_world.cpp depth_camera.cpp flight.cpp outputs.cpp
            flight_video.cpp map_evaluation.cpp gnuplot.cpp report.cpp)
target_include_directories(quadsim_sim PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/quadsim>)
# the models, worlds and configs: in the source tree, or where `cmake --install` puts them
target_compile_definitions(quadsim_sim PRIVATE QUADSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           QUADSIM_INSTALL_DATADIR="${CMAKE_INSTALL_FULL_DATADIR}/quadsim")
set_target_properties(quadsim_sim PROPERTIES EXPORT_NAME sim)
add_dependencies(quadsim_sim quadsim_build_commit)
add_library(quadsim::sim ALIAS quadsim_sim)
target_link_libraries(quadsim_sim PUBLIC quadsim_controllers quadsim_planner_map quadsim_planner_manager quadsim_worlds quadsim_render quadsim_mujoco
                      nlohmann_json::nlohmann_json)

add_executable(quadsim main.cpp)
target_link_libraries(quadsim PRIVATE quadsim_sim quadsim_bench CLI11::CLI11)
