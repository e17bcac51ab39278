cmake_minimum_required(VERSION 3.22)
project(fopid_tune VERSION 0.1.0 LANGUAGES CXX)

# Release by default: the tool's whole point is speed, and a Debug build is 10x slower.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FOPID_BUILD_TESTS "Build the GoogleTest suite" ON)
option(FOPID_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(FOPID_NATIVE "Compile for the host CPU (-march=native)" ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(NLopt CONFIG REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
# No fused multiply-add contraction: GCC's default for C++ lets it choose per loop, so the scalar
# and the vectorised (lock-step) simulations could round differently. With it off, every build
# of the same code computes the same IEEE operations, and simulate_batch equals simulate bit for bit.
add_compile_options(-ffp-contract=off)
if(FOPID_NATIVE)
  add_compile_options(-march=native)
endif()

# ---- the library -------------------------------------------------------------------------------
file(GLOB FOPID_SOURCES CONFIGURE_DEPENDS src/*.cpp src/optimizers/*.cpp)
add_library(fopid ${FOPID_SOURCES})
add_library(fopid::fopid ALIAS fopid)
target_include_directories(fopid PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(fopid PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
                            PRIVATE NLopt::nlopt OpenMP::OpenMP_CXX)
target_compile_definitions(fopid PRIVATE FOPID_VERSION="${PROJECT_VERSION}")

# The paper's scenarios are compiled into the library, so `--scenario circle` works from any
# folder and from an installed binary; scenarios/*.json stay the one source of truth.
file(GLOB FOPID_SCENARIO_FILES CONFIGURE_DEPENDS scenarios/*.json)
set(FOPID_BUILTIN_ENTRIES "")
foreach(scenario_file ${FOPID_SCENARIO_FILES})
  get_filename_component(scenario_name ${scenario_file} NAME_WE)
  file(READ ${scenario_file} scenario_text)
  string(APPEND FOPID_BUILTIN_ENTRIES "    {\"${scenario_name}\", R\"fopidjson(${scenario_text})fopidjson\"},\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${scenario_file})
endforeach()
configure_file(src/builtin_scenarios.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/builtin_scenarios.cpp @ONLY)
target_sources(fopid PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/builtin_scenarios.cpp)
target_include_directories(fopid PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)

# ---- the command-line program ------------------------------------------------------------------
find_package(CLI11 REQUIRED)
file(GLOB FOPID_TUNER_SOURCES CONFIGURE_DEPENDS tuner/*.cpp)
add_executable(fopid_tune ${FOPID_TUNER_SOURCES})
target_link_libraries(fopid_tune PRIVATE fopid::fopid CLI11::CLI11)

# ---- tests -------------------------------------------------------------------------------------
if(FOPID_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  file(GLOB FOPID_TEST_SOURCES CONFIGURE_DEPENDS tests/*_test.cpp)
  add_executable(fopid_tests ${FOPID_TEST_SOURCES})
  target_link_libraries(fopid_tests PRIVATE fopid::fopid GTest::gmock GTest::gtest_main
                                            OpenMP::OpenMP_CXX)
  target_compile_definitions(fopid_tests PRIVATE
    FOPID_TUNE_BINARY="$<TARGET_FILE:fopid_tune>"
    FOPID_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  add_dependencies(fopid_tests fopid_tune)
  gtest_discover_tests(fopid_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  add_test(NAME cli_help COMMAND fopid_tune --help)
  add_test(NAME cli_version COMMAND fopid_tune --version)
  set_tests_properties(cli_version PROPERTIES PASS_REGULAR_EXPRESSION "${PROJECT_VERSION}")
endif()

# ---- benchmarks --------------------------------------------------------------------------------
if(FOPID_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  file(GLOB FOPID_BENCH_SOURCES CONFIGURE_DEPENDS bench/*_bench.cpp)
  foreach(bench_source ${FOPID_BENCH_SOURCES})
    get_filename_component(bench_name ${bench_source} NAME_WE)
    add_executable(${bench_name} ${bench_source})
    target_link_libraries(${bench_name} PRIVATE fopid::fopid benchmark::benchmark OpenMP::OpenMP_CXX)
  endforeach()
endif()
