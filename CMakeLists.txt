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
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
include(GNUInstallDirs)

option(QUADSIM_BUILD_SIM
       "Build the MuJoCo testbed (controllers, worlds, render, sim, bench, quadsim); OFF: the \
planner library, its tests and examples only (Eigen and LBFGSpp)" ON)
option(QUADSIM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(QUADSIM_WERROR "Treat warnings as errors" OFF)
option(QUADSIM_FUZZ "Build the libFuzzer target loader_fuzzer (needs clang; scripts/fuzz.sh)" OFF)

add_compile_options(-Wall -Wextra)
if(QUADSIM_WERROR)
  add_compile_options(-Werror)
endif()
if(QUADSIM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "QUADSIM_FUZZ needs clang (CXX=clang++): libFuzzer is part of clang")
  endif()
  # coverage for libFuzzer in every library, address and undefined-behaviour checks
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(QUADSIM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# --- dependencies (Debian 12 packages; see scripts/setup-deps.sh) -------------------------
# the planner library: Eigen, threads, LBFGSpp (header-only; Debian's liblbfgspp-dev ships no
# CMake package, so its headers are found by hand)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_path(LBFGSPP_INCLUDE_DIR LBFGS.h PATH_SUFFIXES LBFGSpp REQUIRED)
add_library(quadsim_lbfgspp INTERFACE)
target_include_directories(quadsim_lbfgspp INTERFACE ${LBFGSPP_INCLUDE_DIR})
set_target_properties(quadsim_lbfgspp PROPERTIES EXPORT_NAME lbfgspp)
find_package(GTest REQUIRED)

if(QUADSIM_BUILD_SIM)
  find_package(yaml-cpp REQUIRED)
  find_package(fcl REQUIRED)
  find_package(CLI11 REQUIRED)
  find_package(nlohmann_json 3 REQUIRED)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
  pkg_check_modules(FFMPEG REQUIRED IMPORTED_TARGET libavcodec libavformat libavutil libswscale)

  # Debian's mujocoConfig.cmake names a non-existent include directory (libqhull_r), which
  # makes CMake reject the imported target, so MuJoCo is found by hand.
  find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h REQUIRED)
  find_library(MUJOCO_LIBRARY mujoco REQUIRED)
  add_library(quadsim_mujoco INTERFACE)
  target_include_directories(quadsim_mujoco INTERFACE ${MUJOCO_INCLUDE_DIR})
  target_link_libraries(quadsim_mujoco INTERFACE ${MUJOCO_LIBRARY})
  set_target_properties(quadsim_mujoco PROPERTIES EXPORT_NAME mujoco)
endif()

# --- rooms: one library per folder ---------------------------------------------------------
add_subdirectory(planner)
if(QUADSIM_BUILD_SIM)
  add_subdirectory(controllers)
  add_subdirectory(worlds)
  add_subdirectory(render)
  add_subdirectory(sim)
  add_subdirectory(bench)
endif()

# --- tests ---------------------------------------------------------------------------------
enable_testing()
add_subdirectory(tests)

# --- examples (built and run by the tests) ------------------------------------------------
add_executable(custom_planner examples/custom_planner.cpp)
target_link_libraries(custom_planner PRIVATE quadsim::planner)
add_test(NAME Examples.CustomPlanner COMMAND custom_planner)
add_executable(plan_once examples/plan_once.cpp)
target_link_libraries(plan_once PRIVATE quadsim::planner)
add_test(NAME Examples.PlanOnce COMMAND plan_once)
if(QUADSIM_BUILD_SIM)
  add_executable(hover_once examples/hover_once.cpp)
  target_link_libraries(hover_once PRIVATE quadsim::sim)
  add_test(NAME Examples.HoverOnce COMMAND hover_once)
endif()
# the planner installed to a temporary prefix, and plan_once built against it by
# find_package(quadsim) in a project of its own
add_test(NAME Install.FindPackageBuildsPlanOnce
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/test-install.sh ${PROJECT_BINARY_DIR})
set_tests_properties(Install.FindPackageBuildsPlanOnce PROPERTIES TIMEOUT 900)

# --- install: the planner library (and the testbed, when built) as the CMake package `quadsim`
include(CMakePackageConfigHelpers)
set(QUADSIM_INSTALLED_TARGETS quadsim_planner quadsim_planner_map quadsim_planner_search
    quadsim_planner_trajectory quadsim_planner_optimize quadsim_planner_manager quadsim_lbfgspp)
if(QUADSIM_BUILD_SIM)
  list(APPEND QUADSIM_INSTALLED_TARGETS quadsim_sim quadsim_render quadsim_worlds
       quadsim_controllers quadsim_mujoco)
  foreach(room controllers worlds render sim)
    install(DIRECTORY ${room}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/quadsim/${room}
            FILES_MATCHING PATTERN "*.hpp")
  endforeach()
  # what sim::dataDirectory() finds when the source tree is gone
  install(DIRECTORY models configs DESTINATION ${CMAKE_INSTALL_DATADIR}/quadsim)
  install(DIRECTORY worlds/ DESTINATION ${CMAKE_INSTALL_DATADIR}/quadsim/worlds
          FILES_MATCHING PATTERN "*.yaml")
  install(TARGETS quadsim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
install(TARGETS ${QUADSIM_INSTALLED_TARGETS}
        EXPORT quadsimTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/quadsim)
foreach(room planner common)
  install(DIRECTORY ${room}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/quadsim/${room}
          FILES_MATCHING PATTERN "*.hpp")
endforeach()
install(EXPORT quadsimTargets NAMESPACE quadsim::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/quadsim)
configure_package_config_file(cmake/quadsimConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/quadsimConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/quadsim)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/quadsimConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/quadsimConfig.cmake
              ${PROJECT_BINARY_DIR}/quadsimConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/quadsim)
