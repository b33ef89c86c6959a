add_library(quadsim_bench bench.cpp bench_sim.cpp bench_map.cpp bench_search.cpp bench_optimizer.cpp)
target_include_directories(quadsim_bench PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(quadsim_bench PRIVATE QUADSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(quadsim_bench PUBLIC quadsim_sim quadsim_planner_search quadsim_planner_optimize quadsim_planner_manager nlohmann_json::nlohmann_json)
