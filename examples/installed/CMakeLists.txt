# A project of its own that uses the installed package:
#   cmake -S examples/installed -B B -DCMAKE_PREFIX_PATH=PREFIX && cmake --build B
# plan_once links the planner alone; hover_once the testbed, when the package has it.
cmake_minimum_required(VERSION 3.25)
project(quadsim_installed_examples LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(quadsim 0.1 REQUIRED)
add_executable(plan_once ../plan_once.cpp)
target_link_libraries(plan_once PRIVATE quadsim::planner)
if(quadsim_HAS_SIM)
  add_executable(hover_once ../hover_once.cpp)
  target_link_libraries(hover_once PRIVATE quadsim::sim)
endif()
