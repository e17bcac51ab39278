cmake_minimum_required(VERSION 3.22)
project(fopid_tune VERSION 0.1.0 LANGUAGES CXX)

# Release by default: the tool's whole point is speed, and a Debug build is 10x slower.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FOPID_BUILD_TESTS "Build the GoogleTest suite" ON)
option(FOPID_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(FOPID_NATIVE "Compile for the host CPU (-march=native)" ON)
option(FOPID_BUILD_EXAMPLES "Build the example programs in examples/" ON)
option(FOPID_MAN_PAGE "Generate the man page fopid_tune.1 with help2man" ON)
option(FOPID_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer (-O1 -g1)" OFF)
option(FOPID_FUZZ "Also build the libFuzzer target fopid_fuzz_json (clang; implies the above)" OFF)
option(FOPID_MPI "Spread batches over MPI ranks under mpirun when MPI is found (OpenMPI)" ON)
option(FOPID_PYTHON "Build the Python module `import fopid` (pybind11; python/, docs/python.md)" ON)
# Debian's interpreter (/usr/bin/python3, with python3-numpy and pytest) is preferred over the first
# python3 on PATH, which may be another one without them: the module is built for it and its tests
# and tests/independent/ run with it. -DPython3_EXECUTABLE=... chooses another.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python interpreter of the module and the tests")
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(NLopt CONFIG REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
# FFTW3 (Debian libfftw3-dev) ships a pkg-config file, not a CMake package. The prefix names the
# imported target PkgConfig::FOPID_FFTW3, which fopidConfig.cmake recreates for a consumer.
find_package(PkgConfig REQUIRED)
pkg_check_modules(FOPID_FFTW3 REQUIRED IMPORTED_TARGET fftw3)
# pagmo2 (Debian libpagmo-dev; its package config finds Boost serialization, TBB is used inside
# the shared library only): the optimisers of src/tuning/optimizers/pagmo.cpp.
find_package(pagmo 2.18 REQUIRED)

# MPI (Debian libopenmpi-dev), through its C API only: the distributed evaluator and the
# program's start-up. Not found, or FOPID_MPI=OFF: the program runs on one machine's threads.
set(FOPID_HAVE_MPI OFF)
if(FOPID_MPI)
  set(MPI_CXX_SKIP_MPICXX ON)  # the deprecated C++ bindings are not used
  find_package(MPI COMPONENTS CXX)
  if(MPI_CXX_FOUND)
    set(FOPID_HAVE_MPI ON)
    find_program(FOPID_MPIEXEC NAMES mpirun mpiexec)
  else()
    message(STATUS "MPI not found: fopid_tune runs on one machine only (Debian: libopenmpi-dev)")
  endif()
endif()

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
# No fused multiply-add contraction: GCC's default for C++ lets it choose per loop, so the scalar
# and the vectorised (lock-step) simulations could round differently. With it off, every build
# of the same code computes the same IEEE operations, and simulate_batch equals simulate bit for bit.
add_compile_options(-ffp-contract=off)
if(FOPID_NATIVE)
  add_compile_options(-march=native)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    include(cmake/check_slp_miscompile.cmake)
    fopid_check_slp_miscompile(-march=native)
  endif()
endif()
# Sanitizers: -O1 (after the build type's flags, so it wins) keeps the checked tests fast enough;
# -g1 (line tables) gives file and line in every report for a third less compile time than -g;
# any undefined behaviour aborts instead of printing and going on.
if(FOPID_SANITIZE OR FOPID_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -O1 -g1)
  add_link_options(-fsanitize=address,undefined)
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    # clang fuses a*b+c into one rounding where g++ does not, and some tests compare sums bit
    # for bit; the checked build rounds as g++ does.
    add_compile_options(-ffp-contract=off)
  endif()
endif()
if(FOPID_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "FOPID_FUZZ needs clang++ (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # At -O1 with sanitizers clang cannot vectorise the controller's `omp simd` loop, and says so.
  # The coverage instrumentation that guides the fuzzer goes into the library and the fuzzer
  # only (below): the tests and the program do not need it.
  add_compile_options(-Wno-pass-failed)
endif()

# ---- the library -------------------------------------------------------------------------------
file(GLOB_RECURSE FOPID_SOURCES CONFIGURE_DEPENDS src/*.cpp)
if(NOT FOPID_HAVE_MPI)
  list(FILTER FOPID_SOURCES EXCLUDE REGEX "/src/engine/mpi_evaluator\\.cpp$")
endif()
add_library(fopid ${FOPID_SOURCES})
add_library(fopid::fopid ALIAS fopid)
if(FOPID_FUZZ)
  target_compile_options(fopid PRIVATE -fsanitize=fuzzer-no-link)
endif()
# The public headers use C++20 (std::numbers, std::span, designated initialisers): every
# consumer of the target, installed or not, is compiled as C++20 at least.
target_compile_features(fopid PUBLIC cxx_std_20)
target_include_directories(fopid PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(fopid PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
                            PRIVATE NLopt::nlopt Pagmo::pagmo OpenMP::OpenMP_CXX PkgConfig::FOPID_FFTW3)
target_compile_definitions(fopid PRIVATE FOPID_VERSION="${PROJECT_VERSION}")
# The Python module (python/) is a shared object that holds the library: its code must be
# position-independent. This changes no arithmetic (-ffp-contract=off, no fast-math), only how
# addresses are formed.
if(FOPID_PYTHON)
  set_target_properties(fopid PROPERTIES POSITION_INDEPENDENT_CODE ON)
endif()
# pagmo's classes hold Eigen matrices and are copied and destroyed in our code as well as in
# libpagmo, which Debian builds for baseline x86-64: with -march=native (AVX-512) Eigen aligns its
# heap blocks to 64 bytes and frees them its own way, and a block made on one side and freed on
# the other corrupts the heap. The one file that sees pagmo is built for pagmo's target (the
# last -march wins).
set_source_files_properties(src/tuning/optimizers/pagmo.cpp PROPERTIES
                            COMPILE_OPTIONS "-march=x86-64;-mtune=generic")

if(FOPID_HAVE_MPI)
  target_link_libraries(fopid PRIVATE MPI::MPI_CXX)
  target_compile_definitions(fopid PUBLIC FOPID_HAVE_MPI=1)  # mpi_evaluator.hpp is built
endif()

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
configure_file(src/model/builtin_scenarios.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/builtin_scenarios.cpp @ONLY)
target_sources(fopid PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/builtin_scenarios.cpp)
target_include_directories(fopid PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)

# ---- the command-line program ------------------------------------------------------------------
# The program's code is a library of its own (fopid_cli), so that the fuzzer can run its command
# line (tests/fuzz/); fopid_tune is its main() alone.
find_package(CLI11 REQUIRED)
file(GLOB FOPID_TUNER_SOURCES CONFIGURE_DEPENDS tuner/*.cpp)
list(FILTER FOPID_TUNER_SOURCES EXCLUDE REGEX "/tuner/main\\.cpp$")
add_library(fopid_cli STATIC ${FOPID_TUNER_SOURCES})
target_link_libraries(fopid_cli PUBLIC fopid::fopid CLI11::CLI11)
if(FOPID_HAVE_MPI)
  target_link_libraries(fopid_cli PUBLIC MPI::MPI_CXX)  # MPI_Init, the workers, MPI_Finalize
endif()
add_executable(fopid_tune tuner/main.cpp)
target_link_libraries(fopid_tune PRIVATE fopid_cli)

# The Padula–Visioli rule controllers that scripts/reproduce-benchmarks.sh starts from.
add_executable(padula_visioli_cells bench/padula_visioli_cells.cpp)
target_link_libraries(padula_visioli_cells PRIVATE fopid::fopid)

# The man pages, made by help2man from the program's own --help and --version, so that they
# cannot drift from the flags: fopid_tune.1 (the commands, with packaging/fopid_tune.h2m for what
# --help has not: exit status, outputs, examples) and fopid_tune-<command>.1 with each command's
# flags (git's layout: help2man reads one help text a page). The bash completion is
# packaging/fopid_tune.bash. tests/cli/cli_docs_test.cpp checks that they cover every command
# and flag.
if(FOPID_MAN_PAGE)
  find_program(FOPID_HELP2MAN help2man)
  if(NOT FOPID_HELP2MAN)
    message(FATAL_ERROR "help2man not found (Debian: help2man, see scripts/install-deps.sh); "
                        "install it or configure with -DFOPID_MAN_PAGE=OFF")
  endif()
  set(FOPID_MAN_DIR ${CMAKE_CURRENT_BINARY_DIR}/man)
  set(FOPID_MAN_PAGES ${FOPID_MAN_DIR}/fopid_tune.1)
  add_custom_command(
    OUTPUT ${FOPID_MAN_DIR}/fopid_tune.1
    COMMAND ${CMAKE_COMMAND} -E make_directory ${FOPID_MAN_DIR}
    COMMAND ${FOPID_HELP2MAN} --no-info --no-discard-stderr
            --include=${CMAKE_CURRENT_SOURCE_DIR}/packaging/fopid_tune.h2m
            --output=${FOPID_MAN_DIR}/fopid_tune.1 $<TARGET_FILE:fopid_tune>
    DEPENDS fopid_tune ${CMAKE_CURRENT_SOURCE_DIR}/packaging/fopid_tune.h2m
    COMMENT "Generating the man page fopid_tune.1 (help2man)"
    VERBATIM)
  set(FOPID_COMMAND_NAMES
      "tune|tune the gains by evolutionary search over closed-loop simulations"
      "simulate|simulate the closed loop for given gains"
      "plot|draw the figures of a result file with gnuplot"
      "eval|evaluate candidate gains read as JSON lines on standard input"
      "report|write the Markdown report of result files"
      "study|compare optimisers and controller structures over K seeds each"
      "analyze|loop margins and the long-horizon probe of given gains"
      "export|write the controller exactly as tuned, as JSON or a C99 header")
  foreach(entry ${FOPID_COMMAND_NAMES})
    string(REPLACE "|" ";" entry "${entry}")
    list(GET entry 0 command)
    list(GET entry 1 summary)
    set(page ${FOPID_MAN_DIR}/fopid_tune-${command}.1)
    add_custom_command(
      OUTPUT ${page}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${FOPID_MAN_DIR}
      COMMAND ${FOPID_HELP2MAN} --no-info --no-discard-stderr "--help-option=${command} --help"
              "--version-string=fopid_tune-${command} (fopid_tune) ${PROJECT_VERSION}"
              "--name=${summary}"
              --include=${CMAKE_CURRENT_SOURCE_DIR}/packaging/fopid_tune-command.h2m
              --output=${page} $<TARGET_FILE:fopid_tune>
      DEPENDS fopid_tune ${CMAKE_CURRENT_SOURCE_DIR}/packaging/fopid_tune-command.h2m
      COMMENT "Generating the man page fopid_tune-${command}.1 (help2man)"
      VERBATIM)
    list(APPEND FOPID_MAN_PAGES ${page})
  endforeach()
  add_custom_target(fopid_tune_man ALL DEPENDS ${FOPID_MAN_PAGES})
endif()

# ---- installation: headers, library, program, and the CMake package fopid::fopid ---------------
# A consumer does `find_package(fopid)` and links `fopid::fopid`. Eigen3 and nlohmann_json are
# PUBLIC (the headers use them); NLopt, OpenMP and FFTW3 are PRIVATE, but a static libfopid.a still
# needs them at the consumer's link step, so fopidConfig.cmake finds them too in that case
# (pagmo too, PRIVATE as well).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(FOPID_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/fopid)
get_target_property(FOPID_LIBRARY_TYPE fopid TYPE)
if(FOPID_LIBRARY_TYPE STREQUAL "STATIC_LIBRARY")
  set(FOPID_STATIC_LIBRARY ON)
else()
  set(FOPID_STATIC_LIBRARY OFF)
endif()
install(TARGETS fopid EXPORT fopidTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/fopid DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS fopid_tune RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(FOPID_MAN_PAGE)
  install(FILES ${FOPID_MAN_PAGES} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
endif()
install(FILES packaging/fopid_tune.bash DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions
        RENAME fopid_tune)
install(EXPORT fopidTargets NAMESPACE fopid:: FILE fopidTargets.cmake
        DESTINATION ${FOPID_INSTALL_CMAKEDIR})
configure_package_config_file(cmake/fopidConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/fopidConfig.cmake
                              INSTALL_DESTINATION ${FOPID_INSTALL_CMAKEDIR})
# 0.x: a minor version may change the interface.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/fopidConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/fopidConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/fopidConfigVersion.cmake
        DESTINATION ${FOPID_INSTALL_CMAKEDIR})

# ---- examples ----------------------------------------------------------------------------------
if(FOPID_BUILD_EXAMPLES)
  add_executable(standalone_controller examples/standalone_controller.cpp)
  target_link_libraries(standalone_controller PRIVATE fopid::fopid)
endif()

# ---- tests -------------------------------------------------------------------------------------
if(FOPID_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  file(GLOB_RECURSE FOPID_TEST_SOURCES CONFIGURE_DEPENDS tests/*_test.cpp)
  list(FILTER FOPID_TEST_SOURCES EXCLUDE REGEX "/tests/(consumer|fuzz|mpi)/")
  # The program's one table from library fields to flags is tested on its own too.
  add_executable(fopid_tests ${FOPID_TEST_SOURCES} tuner/flag_names.cpp)
  # The test code itself at -O1 (the library it tests keeps the build type's -O3): it compiles a
  # quarter faster, and without -ffast-math the optimisation level changes no IEEE result.
  target_compile_options(fopid_tests PRIVATE -O1)
  # src/: the internal headers some tests check directly (engine/simulation_batch.hpp).
  target_include_directories(fopid_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/tests
                                                 ${CMAKE_CURRENT_SOURCE_DIR}/tuner
                                                 ${CMAKE_CURRENT_SOURCE_DIR}/src)
  # zlib: the figure tests decode the PNGs (tests/support/figure_checks.hpp); dl:
  # tests/outputs/controller_export_test.cpp loads the compiled C header.
  find_package(ZLIB REQUIRED)
  target_link_libraries(fopid_tests PRIVATE fopid::fopid GTest::gmock GTest::gtest_main
                                            OpenMP::OpenMP_CXX ZLIB::ZLIB ${CMAKE_DL_LIBS})
  # The C compiler that checks the exported C header (tests/control/export_test.cpp); "" skips that test.
  find_program(FOPID_C_COMPILER NAMES gcc cc clang)
  if(NOT FOPID_C_COMPILER)
    set(FOPID_C_COMPILER "")
  endif()
  # The paths the tests need (the tool, the source and build trees, the C compiler, CMake, the man
  # pages) in one generated source file, not in compile definitions: a definition that holds an
  # absolute path differs between two clones and makes ccache miss every test file of a fresh
  # clone (.ci/run), where now only this file misses (tests/support/build_paths.hpp).
  set(FOPID_MAN_DIR_FOR_TESTS "")
  if(FOPID_MAN_PAGE)
    set(FOPID_MAN_DIR_FOR_TESTS "${FOPID_MAN_DIR}")
  endif()
  file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/fopid_build_paths.cpp CONTENT
       "// Written by CMakeLists.txt (file(GENERATE)): tests/support/build_paths.hpp declares these.\n\
#include \"support/build_paths.hpp\"\n\
namespace fopid::testing_support::build_paths {\n\
const char* const kTuneBinary = R\"==($<TARGET_FILE:fopid_tune>)==\";\n\
const char* const kSourceDir = R\"==(${CMAKE_CURRENT_SOURCE_DIR})==\";\n\
const char* const kBuildDir = R\"==(${CMAKE_BINARY_DIR})==\";\n\
const char* const kCCompiler = R\"==(${FOPID_C_COMPILER})==\";\n\
const char* const kCMakeCommand = R\"==(${CMAKE_COMMAND})==\";\n\
const char* const kManDir = R\"==(${FOPID_MAN_DIR_FOR_TESTS})==\";\n\
}  // namespace fopid::testing_support::build_paths\n")
  target_sources(fopid_tests PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/fopid_build_paths.cpp)
  add_dependencies(fopid_tests fopid_tune)
  if(FOPID_MAN_PAGE)
    add_dependencies(fopid_tests fopid_tune_man)
    target_compile_definitions(fopid_tests PRIVATE FOPID_HAVE_MAN_PAGES=1)
  endif()
  # One CTest entry per suite, listed after each build (cmake/gtest_suites.cmake): one process a
  # suite, not one a test (~1000 processes of 0.06-0.2 s each). The signal tests, in suites named
  # ...Signal, stay one entry per test (label "signal"), with a timeout that a lost signal meets
  # long before a test's finite budget would end: `ctest -L signal --repeat until-fail:20`.
  set(FOPID_TEST_ENTRIES ${CMAKE_CURRENT_BINARY_DIR}/fopid_tests_entries.cmake)
  # The sources, for each suite's folder label (library, cli, docs).
  set(FOPID_TEST_SOURCES_FILE ${CMAKE_CURRENT_BINARY_DIR}/fopid_tests_sources.txt)
  list(JOIN FOPID_TEST_SOURCES "\n" FOPID_TEST_SOURCES_TEXT)
  file(WRITE ${FOPID_TEST_SOURCES_FILE} "${FOPID_TEST_SOURCES_TEXT}\n")
  add_custom_command(TARGET fopid_tests POST_BUILD
    COMMAND ${CMAKE_COMMAND} -D TEST_EXECUTABLE=$<TARGET_FILE:fopid_tests> -D CTEST_FILE=${FOPID_TEST_ENTRIES}
            -D "SINGLE_REGEX=Signal$" -D SINGLE_TIMEOUT=120 -D SINGLE_LABEL=signal
            -D SUITE_TIMEOUT=300 -D SUITE_LABEL=suite -D SOURCES_FILE=${FOPID_TEST_SOURCES_FILE}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/gtest_suites.cmake
    COMMENT "Listing the suites of fopid_tests for CTest"
    VERBATIM)
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/fopid_tests_include.cmake
       "if(EXISTS [==[${FOPID_TEST_ENTRIES}]==])\n  include([==[${FOPID_TEST_ENTRIES}]==])\n"
       "else()\n  add_test(fopid_tests_NOT_BUILT fopid_tests_NOT_BUILT)\nendif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_BINARY_DIR}/fopid_tests_include.cmake)
  # mpirun --oversubscribe -np 3 fopid_tune ... (tests/mpi/): OpenMPI refuses to run as root
  # without the two variables, and CI runs as root.
  if(FOPID_HAVE_MPI AND FOPID_MPIEXEC)
    file(GLOB FOPID_MPI_TEST_SOURCES CONFIGURE_DEPENDS tests/mpi/*_test.cpp)
    add_executable(fopid_mpi_tests ${FOPID_MPI_TEST_SOURCES} ${CMAKE_CURRENT_BINARY_DIR}/fopid_build_paths.cpp)
    target_include_directories(fopid_mpi_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/tests)
    target_link_libraries(fopid_mpi_tests PRIVATE fopid nlohmann_json::nlohmann_json GTest::gmock
                                                  GTest::gtest_main)
    target_compile_definitions(fopid_mpi_tests PRIVATE FOPID_MPIEXEC="${FOPID_MPIEXEC}")
    add_dependencies(fopid_mpi_tests fopid_tune)
    # Listed from the source at configure time (gtest_discover_tests would mangle the
    # two-variable ENVIRONMENT list).
    gtest_add_tests(TARGET fopid_mpi_tests SOURCES ${FOPID_MPI_TEST_SOURCES} TEST_LIST FOPID_MPI_TESTS)
    # Each runs 3 ranks (PROCESSORS 3: CTest gives it every slot of -j2 or -j3) and one at a time
    # (RESOURCE_LOCK), so that two jobs never share the cores; label "mpi".
    set_tests_properties(${FOPID_MPI_TESTS} PROPERTIES TIMEOUT 120 PROCESSORS 3 RESOURCE_LOCK mpirun LABELS mpi
                         ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
  endif()
  # The layer rule of src/ and include/fopid/ (cmake/check_layers.cmake).
  add_test(NAME layering COMMAND ${CMAKE_COMMAND} -DFOPID_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}
                                 -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/check_layers.cmake)
  add_test(NAME cli_help COMMAND fopid_tune --help)
  add_test(NAME cli_version COMMAND fopid_tune --version)
  set_tests_properties(cli_version PROPERTIES PASS_REGULAR_EXPRESSION "^fopid_tune ${PROJECT_VERSION}\n$")
  # Installs into a folder of the build tree and builds tests/consumer/ against the package.
  add_test(NAME install_consumer
           COMMAND ${CMAKE_COMMAND} -DFOPID_BUILD_DIR=${CMAKE_BINARY_DIR}
                   -DFOPID_CONSUMER_SOURCE=${CMAKE_CURRENT_SOURCE_DIR}/tests/consumer
                   -DFOPID_WORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install-consumer-test
                   -DFOPID_CXX_COMPILER=${CMAKE_CXX_COMPILER}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/consumer/run_consumer_test.cmake)
  set_tests_properties(install_consumer PROPERTIES TIMEOUT 600)
  # examples/scipy_de.py driving `fopid_tune eval` for a tiny budget; skipped without SciPy.
  add_test(NAME example_scipy_de
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/run_scipy_example.sh $<TARGET_FILE:fopid_tune>
                   ${CMAKE_CURRENT_SOURCE_DIR}/examples/scipy_de.py)
  set_tests_properties(example_scipy_de PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
  # The second implementation of docs/model.md (tests/independent/: Python's standard library
  # only) against the tool: the costs recorded by short tuning runs, the closed loops of every
  # law, operator, plant and model flag, and the loop margins of §10.
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  add_test(NAME independent_model_costs
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/independent/tuned_costs_test.py
                   $<TARGET_FILE:fopid_tune>)
  add_test(NAME independent_simulated_costs
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/independent/simulated_costs_test.py
                   $<TARGET_FILE:fopid_tune> ${CMAKE_CURRENT_SOURCE_DIR})
  add_test(NAME independent_loop_margins
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/independent/loop_margins.py
                   $<TARGET_FILE:fopid_tune>)
  # The committed gains to deploy (results/deployable.json, tune --deployable) and a short
  # --deployable run of this build, re-checked with the torque limit applied and on the linear
  # loop by a second implementation (tests/independent/deployable_check.py).
  add_test(NAME independent_deployable
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/independent/deployable_check.py
                   ${CMAKE_CURRENT_SOURCE_DIR}/results/deployable.json --require-deployable
                   --fopid-tune $<TARGET_FILE:fopid_tune>)
  # The committed Padula–Visioli benchmark (results/benchmarks/padula_visioli.json) against its
  # own rule tables, frequency response and plant_model.py's loop (tests/independent/).
  add_test(NAME independent_padula_visioli
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/independent/padula_visioli_check.py)  # NumPy
  add_test(NAME independent_frequency_specs
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/independent/frequency_specs_check.py)
  set_tests_properties(independent_model_costs independent_simulated_costs independent_loop_margins
                       independent_deployable independent_padula_visioli independent_frequency_specs PROPERTIES TIMEOUT 300 LABELS independent)
  if(FOPID_BUILD_EXAMPLES)
    add_test(NAME example_standalone_controller COMMAND standalone_controller)
    add_test(NAME example_standalone_offset_point COMMAND standalone_controller --offset-point)
  endif()
endif()

# ---- the Python module `import fopid` (python/CMakeLists.txt; after the tests: its pytest entry) -
if(FOPID_PYTHON)
  add_subdirectory(python)
endif()

# ---- fuzzing: the JSON and flag-text loaders, the plant expressions (tests/fuzz/, run by .ci/run) -
# The one target also runs the command line (argv through to its refusal, without the work) and
# the lines of `eval`, from the same inputs.
if(FOPID_FUZZ)
  add_executable(fopid_fuzz_json tests/fuzz/json_loader_fuzzer.cpp)
  target_link_libraries(fopid_fuzz_json PRIVATE fopid::fopid fopid_cli)
  target_include_directories(fopid_fuzz_json PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src   # json_reader
                                                     ${CMAKE_CURRENT_SOURCE_DIR}/tuner)  # program.hpp
  target_compile_options(fopid_fuzz_json PRIVATE -fsanitize=fuzzer-no-link)
  target_link_options(fopid_fuzz_json PRIVATE -fsanitize=fuzzer)
  # The --plant expression and plant files (seeds: tests/fuzz/plant_corpus/).
  add_executable(fopid_fuzz_plant_expression tests/fuzz/plant_expression_fuzzer.cpp)
  target_link_libraries(fopid_fuzz_plant_expression PRIVATE fopid::fopid)
  target_include_directories(fopid_fuzz_plant_expression PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_compile_options(fopid_fuzz_plant_expression PRIVATE -fsanitize=fuzzer-no-link)
  target_link_options(fopid_fuzz_plant_expression PRIVATE -fsanitize=fuzzer)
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
  # The strict JSON reader is internal (src/support/json_reader.hpp).
  target_include_directories(json_parse_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
endif()
