include(GoogleTest)

# one test program per room; tests/<room>/<topic>_test.cpp mirrors <room>/<topic>.cpp
function(quadsim_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE QUADSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(QUADSIM_BUILD_SIM)
    target_compile_definitions(${name} PRIVATE QUADSIM_BINARY="$<TARGET_FILE:quadsim>")
  endif()
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
endfunction()

quadsim_test(common_tests SOURCES common/fields_test.cpp)
quadsim_test(planner_map_tests
  SOURCES planner/map/raycast_test.cpp planner/map/voxel_map_test.cpp planner/map/esdf_test.cpp
  LIBS quadsim_planner_map)
quadsim_test(planner_search_tests
  SOURCES planner/search/astar_test.cpp planner/search/jps_test.cpp planner/search/mjps_test.cpp
          planner/search/front_end_contract_test.cpp
          planner/search/path_postprocess_test.cpp
  LIBS quadsim_planner_search)
quadsim_test(planner_trajectory_tests
  SOURCES planner/trajectory/uniform_bspline_test.cpp
  LIBS quadsim_planner_trajectory)
quadsim_test(planner_optimize_tests
  SOURCES planner/optimize/cost_terms_test.cpp planner/optimize/safety_zero_points_test.cpp
          planner/optimize/bspline_optimizer_test.cpp planner/optimize/time_reallocation_test.cpp
          planner/optimize/baseline_terms_test.cpp
  LIBS quadsim_planner_optimize)
quadsim_test(planner_manager_tests
  SOURCES planner/manager/mjps_planner_test.cpp planner/manager/baseline_planners_test.cpp planner/manager/trajectory_manager_test.cpp
          planner/manager/voxel_map_view_test.cpp
  LIBS quadsim_planner_manager)
if(NOT QUADSIM_BUILD_SIM)
  return()
endif()
quadsim_test(controllers_tests
  SOURCES controllers/pid_test.cpp controllers/mixer_test.cpp controllers/flight_state_machine_test.cpp
  LIBS quadsim_controllers)
quadsim_test(worlds_tests
  SOURCES worlds/loader_test.cpp worlds/forest_test.cpp worlds/clearance_test.cpp worlds/mjcf_test.cpp
  LIBS quadsim_worlds)
quadsim_test(models_tests SOURCES models/quadrotor_model_test.cpp LIBS quadsim_sim)
quadsim_test(render_tests SOURCES render/video_encoder_test.cpp render/scene_renderer_test.cpp LIBS quadsim_sim PkgConfig::FFMPEG)
quadsim_test(sim_tests
  SOURCES sim/config_test.cpp sim/reference_test.cpp sim/flight_test.cpp sim/step_response_test.cpp
          sim/cli_test.cpp sim/faults_test.cpp sim/flight_video_test.cpp sim/depth_camera_test.cpp sim/map_accuracy_test.cpp
          sim/outputs_test.cpp
  LIBS quadsim_sim PkgConfig::FFMPEG)
add_dependencies(sim_tests quadsim)
quadsim_test(fuzz_tests
  SOURCES fuzz/loaders_fuzz_test.cpp fuzz/loader_fuzz.cpp fuzz/mutator.cpp
  LIBS quadsim_sim)
if(QUADSIM_FUZZ)
  add_executable(loader_fuzzer fuzz/loader_fuzzer.cpp fuzz/loader_fuzz.cpp)
  target_link_libraries(loader_fuzzer PRIVATE quadsim_sim)
  target_link_options(loader_fuzzer PRIVATE -fsanitize=fuzzer)
endif()

# the GNU parallel recipe with two shards: both shards flown and merged into one sweep
add_test(NAME Scripts.SweepParallelTwoShards
         COMMAND bash -c "out=$(mktemp -d) && trap 'rm -rf $out' EXIT && \
QUADSIM=$<TARGET_FILE:quadsim> bash ${PROJECT_SOURCE_DIR}/scripts/sweep-parallel.sh $out/sweep 2 \
--seeds 1-2 && test $(wc -l < $out/sweep/runs.jsonl) -eq 2 && grep -q '\"runs\": 2' $out/sweep/sweep.json")
set_tests_properties(Scripts.SweepParallelTwoShards PROPERTIES TIMEOUT 300)
