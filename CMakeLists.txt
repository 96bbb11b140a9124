cmake_minimum_required(VERSION 3.25)
project(mcnn VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Modular Cerebellar-like Neural Networks for adaptive robot control")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MCNN_WERROR "Treat warnings in mcnn's own code as errors" OFF)
option(MCNN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MCNN_BUILD_TESTS "Build the unit tests" ON)
option(MCNN_BUILD_BENCH "Build the benchmarks" ON)
option(MCNN_BUILD_APPS "Build the mcnn command-line program" ON)
option(MCNN_BUILD_PYTHON "Build the Python package (needs pybind11-dev and python3-dev)" ON)
option(MCNN_FUZZ "Build the libFuzzer harnesses of fuzz/ (clang; every target instrumented; scripts/fuzz)" OFF)

include(GNUInstallDirs)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(mujoco 2.2 REQUIRED)

# Warning flags for our own targets only (third-party headers come in as SYSTEM includes).
add_library(mcnn_warnings INTERFACE)
target_compile_options(mcnn_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
                       $<$<BOOL:${MCNN_WERROR}>:-Werror>
                       # GCC 12 reports false positives inside libstdc++ string/algorithm code at -O2/-O3
                       # (GCC bugs 105329 and 105651); they are not about our code.
                       $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict -Wno-stringop-overflow>)
# Sanitizers apply to every target of the build: mixing instrumented and plain translation units is
# not safe (e.g. Eigen switches to its own aligned allocator under AddressSanitizer).
if(MCNN_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Fuzzing: coverage instrumentation and the sanitizers on every target, the harnesses in fuzz/.
if(MCNN_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "MCNN_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

add_library(mcnn
  src/learning/lwpr_parameters.cpp
  src/learning/lwpr.cpp
  src/learning/lwpr_structure.cpp
  src/learning/lwpr_update.cpp
  src/learning/lwpr_prediction.cpp
  src/learning/lwpr_serialization.cpp
  src/io/atomic_file.cpp
  src/io/numeric_table.cpp
  src/io/column_selection.cpp
  src/io/yaml_reader.cpp
  src/learning/lwpr_config_yaml.cpp
  src/learning/lwpr_benchmarks.cpp
  src/learning/rff_rls_parameters.cpp
  src/learning/ard_marginal_likelihood.cpp
  src/learning/rff_rls.cpp
  src/learning/rff_rls_config_yaml.cpp
  src/cerebellum/circuit_parameters.cpp
  src/cerebellum/circuit.cpp
  src/cerebellum/circuit_state.cpp
  src/cerebellum/lwpr_granular_layer.cpp
  src/cerebellum/rff_rls_granular_layer.cpp
  src/cerebellum/per_joint_granular_layer.cpp
  src/cerebellum/granular_layer_registry.cpp
  src/cerebellum/circuit_config_yaml.cpp
  src/cerebellum/circuit_serialization.cpp
  src/cerebellum/replay.cpp
  src/cerebellum/network.cpp
  src/io/csv_table.cpp
  src/control/planner.cpp
  src/control/planner_registry.cpp
  src/control/pid.cpp
  src/control/architecture.cpp
  src/control/auto_scaling.cpp
  src/control/dead_time_predictor.cpp
  src/control/pid_ring_guard.cpp
  src/control/inverse_model.cpp
  src/control/position_pid.cpp
  src/control/cerebellar_controller.cpp
  src/control/controller_config_yaml.cpp
  src/control/presets.cpp
  src/plants/rigid_body_plant.cpp
  src/plants/pendulum.cpp
  src/plants/two_link_arm.cpp
  src/plants/joint_chain.cpp
  src/plants/sensor_model.cpp
  src/plants/actuator_model.cpp
  src/plants/torque_disturbance.cpp
  src/plants/mujoco_plant.cpp
  src/plants/plant_registry.cpp
  src/experiments/experiment_config.cpp
  src/experiments/experiment_document.cpp
  src/experiments/memory_estimate.cpp
  src/experiments/inverse_dynamics_dataset.cpp
  src/experiments/output_manifest.cpp
  src/experiments/statistics.cpp
  src/experiments/runner.cpp
)
add_library(mcnn::mcnn ALIAS mcnn)
target_include_directories(mcnn PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(mcnn PUBLIC Eigen3::Eigen yaml-cpp fmt::fmt PRIVATE mujoco::mujoco nlohmann_json::nlohmann_json
                      $<BUILD_INTERFACE:mcnn_warnings>)
set_target_properties(mcnn PROPERTIES POSITION_INDEPENDENT_CODE ON VERSION ${PROJECT_VERSION} SOVERSION 0)
target_compile_definitions(mcnn PRIVATE MCNN_VERSION="${PROJECT_VERSION}")
# We never read errno after maths calls; without this, every sqrt() carries a branch to the errno path.
target_compile_options(mcnn PRIVATE -fno-math-errno)

if(MCNN_BUILD_PYTHON)
  # Debian's interpreter (with numpy, pytest) unless one is given: another python3 first on PATH may lack them.
  if(NOT Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  add_subdirectory(python)
endif()
if(MCNN_BUILD_APPS)
  find_package(CLI11 REQUIRED)
  add_subdirectory(apps)
  add_subdirectory(examples)
endif()
if(MCNN_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(MCNN_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
if(MCNN_FUZZ)
  add_subdirectory(fuzz)
endif()

# ---- install: headers, library, CMake package, pkg-config ----
install(TARGETS mcnn EXPORT mcnnTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/mcnn DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT mcnnTargets NAMESPACE mcnn:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mcnn)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/mcnnConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/mcnnConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mcnn)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/mcnnConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/mcnnConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/mcnnConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mcnn)
# The .pc file locates the prefix relative to itself, so an installed tree can be moved.
file(RELATIVE_PATH MCNN_PC_TO_PREFIX "/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/")
configure_file(cmake/mcnn.pc.in ${CMAKE_CURRENT_BINARY_DIR}/mcnn.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/mcnn.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
