cmake_minimum_required(VERSION 3.25)
project(quadsim VERSION 0.1.0 LANGUAGES CXX)

# --- build settings -------------------------------------------------------------------------
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(QUADSIM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(QUADSIM_WERROR "Treat warnings as errors" OFF)

add_compile_options(-Wall -Wextra)
if(QUADSIM_WERROR)
  add_compile_options(-Werror)
endif()
if(QUADSIM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# --- dependencies (Debian 12 packages; see scripts/setup-deps.sh) -------------------------
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(fcl REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(GTest REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(FFMPEG REQUIRED IMPORTED_TARGET libavcodec libavformat libavutil libswscale)

# Debian's mujocoConfig.cmake names a non-existent include directory (libqhull_r), which makes
# CMake reject the imported target, so MuJoCo is found by hand.
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h REQUIRED)
find_library(MUJOCO_LIBRARY mujoco REQUIRED)
add_library(quadsim_mujoco INTERFACE)
target_include_directories(quadsim_mujoco INTERFACE ${MUJOCO_INCLUDE_DIR})
target_link_libraries(quadsim_mujoco INTERFACE ${MUJOCO_LIBRARY})

# --- rooms: one library per folder ---------------------------------------------------------
add_subdirectory(planner)
add_subdirectory(controllers)
add_subdirectory(worlds)
add_subdirectory(render)
add_subdirectory(sim)
add_subdirectory(bench)

# --- tests ---------------------------------------------------------------------------------
enable_testing()
add_subdirectory(tests)

# --- examples (built and run by the tests) ------------------------------------------------
add_executable(custom_planner examples/custom_planner.cpp)
target_link_libraries(custom_planner PRIVATE quadsim_planner_manager)
add_test(NAME Examples.CustomPlanner COMMAND custom_planner)
