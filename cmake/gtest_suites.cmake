# Lists a GoogleTest program's tests after each build and writes the CTest file that registers
# them: one CTest entry per suite (one process runs the whole suite: the suite's start-up and its
# shared fixtures once, not once a test), except the suites whose name matches SINGLE_REGEX,
# which get one entry per test (the signal tests: each its own timeout, and repeatable alone).
# Run by CMakeLists.txt as a POST_BUILD step (cmake -P), as GoogleTest.cmake's
# gtest_discover_tests does, because the list is known only once the program is built.
#
# Each suite entry also carries the label of the tests/ folder whose source defines the suite
# (SOURCES_FILE: the program's source files, one a line, read afresh each build): "library" for
# the layers of the library (support, model, control, sim, analysis, tuning, outputs), else the
# folder's name ("cli", "docs"); and "catalogue" for a suite of the bad-input catalogue (a name
# ending in Catalogue). .ci/run runs `-L 'library|catalogue'` under the sanitizers.
#
# Variables: TEST_EXECUTABLE, CTEST_FILE (written), PREFIX (of the entry names, "" for none),
# SINGLE_REGEX, SUITE_TIMEOUT, SINGLE_TIMEOUT (seconds), SINGLE_LABEL, SUITE_LABEL, SOURCES_FILE.
execute_process(COMMAND "${TEST_EXECUTABLE}" --gtest_list_tests
                OUTPUT_VARIABLE listing ERROR_VARIABLE errors RESULT_VARIABLE status TIMEOUT 60)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "${TEST_EXECUTABLE} --gtest_list_tests failed (${status}): ${errors}")
endif()

# The listing: "Suite." lines, each followed by "  Test" lines (a parameterised test may carry
# "  # GetParam() = ..." after its name).
string(REPLACE ";" "\\;" listing "${listing}")
string(REPLACE "\n" ";" lines "${listing}")
set(suites "")
set(suite "")
foreach(line IN LISTS lines)
  if(line MATCHES "^([^ #][^ ]*)\\.$")
    set(suite "${CMAKE_MATCH_1}")
    list(APPEND suites "${suite}")
    set(tests_of_${suite} "")
  elseif(line MATCHES "^  ([^ ]+)" AND NOT suite STREQUAL "")
    set(test "${CMAKE_MATCH_1}")
    if(NOT test MATCHES "^DISABLED_")  # not run, so not listed: ctest would count them as passed
      list(APPEND "tests_of_${suite}" "${test}")
    endif()
  endif()
endforeach()

# The folder of each suite: tests/FOLDER/..._test.cpp defines it with TEST, TEST_F or TEST_P.
file(STRINGS "${SOURCES_FILE}" sources)
foreach(source IN LISTS sources)
  if(NOT source MATCHES "/tests/([^/]+)/[^/]+$")
    continue()
  endif()
  set(folder "${CMAKE_MATCH_1}")
  if(folder MATCHES "^(support|model|control|sim|analysis|tuning|outputs)$")
    set(folder "library")
  endif()
  file(STRINGS "${source}" definitions REGEX "^TEST(_F|_P)?\\([A-Za-z0-9_]+,")
  foreach(definition IN LISTS definitions)
    string(REGEX REPLACE "^TEST(_F|_P)?\\(([A-Za-z0-9_]+),.*" "\\2" defined "${definition}")
    set("folder_of_${defined}" "${folder}")
  endforeach()
endforeach()

set(script "# Written by cmake/gtest_suites.cmake from ${TEST_EXECUTABLE} --gtest_list_tests\n")
foreach(suite IN LISTS suites)
  if("${tests_of_${suite}}" STREQUAL "")
    continue()  # every test of the suite disabled
  endif()
  if(suite MATCHES "${SINGLE_REGEX}")
    foreach(test IN LISTS "tests_of_${suite}")
      set(name "${PREFIX}${suite}.${test}")
      string(APPEND script
             "add_test([==[${name}]==] [==[${TEST_EXECUTABLE}]==] [==[--gtest_filter=${suite}.${test}]==])\n"
             "set_tests_properties([==[${name}]==] PROPERTIES TIMEOUT ${SINGLE_TIMEOUT} LABELS ${SINGLE_LABEL})\n")
    endforeach()
  else()
    set(name "${PREFIX}${suite}")
    # A parameterised suite is listed as Instantiation/Suite.
    string(REGEX REPLACE "^.*/" "" defined "${suite}")
    set(labels "${SUITE_LABEL}")
    if(DEFINED "folder_of_${defined}")
      list(APPEND labels "${folder_of_${defined}}")
    endif()
    if(defined MATCHES "Catalogue$")
      list(APPEND labels "catalogue")
    endif()
    string(APPEND script
           "add_test([==[${name}]==] [==[${TEST_EXECUTABLE}]==] [==[--gtest_filter=${suite}.*]==])\n"
           "set_tests_properties([==[${name}]==] PROPERTIES TIMEOUT ${SUITE_TIMEOUT} LABELS \"${labels}\")\n")
  endif()
endforeach()
file(WRITE "${CTEST_FILE}" "${script}")
