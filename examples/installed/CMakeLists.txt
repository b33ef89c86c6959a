# A project of its own that uses the installed planner library:
#   cmake -S examples/installed -B B -DCMAKE_PREFIX_PATH=PREFIX && cmake --build B
cmake_minimum_required(VERSION 3.25)
project(plan_once_installed LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(quadsim 0.1 REQUIRED)
add_executable(plan_once ../plan_once.cpp)
target_link_libraries(plan_once PRIVATE quadsim::planner)
