# The Python module `import fopid` (docs/python.md): a thin pybind11 binding over the library,
# built into <build>/python/fopid/ (a package folder: PYTHONPATH=<build>/python finds it) and
# installed where Debian's python3 looks.
# The interpreter is the top level's Python3_EXECUTABLE (Debian's /usr/bin/python3 by default).
find_package(Python3 COMPONENTS Interpreter Development.Module)
if(NOT Python3_Development.Module_FOUND)
  message(FATAL_ERROR "The Python module needs Python's headers (Debian: python3-dev, see scripts/install-deps.sh); "
                      "install them or configure with -DFOPID_PYTHON=OFF")
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(FATAL_ERROR "pybind11 not found (Debian: pybind11-dev python3-pybind11, see scripts/install-deps.sh); "
                      "install it or configure with -DFOPID_PYTHON=OFF")
endif()
message(STATUS "Python module fopid: pybind11 ${pybind11_VERSION} for ${Python3_EXECUTABLE} (${Python3_VERSION})")

file(GLOB FOPID_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# NO_EXTRAS: no link-time optimisation of the binding (it only converts and calls the library; a
# quicker link).
pybind11_add_module(fopid_python NO_EXTRAS ${FOPID_PYTHON_SOURCES})
set(FOPID_PYTHON_PACKAGE_DIR ${CMAKE_BINARY_DIR}/python/fopid)
set_target_properties(fopid_python PROPERTIES OUTPUT_NAME _fopid LIBRARY_OUTPUT_DIRECTORY ${FOPID_PYTHON_PACKAGE_DIR})
# The library's internal headers (src/) are not used: the binding sees the public API only.
target_link_libraries(fopid_python PRIVATE fopid::fopid)
target_compile_definitions(fopid_python PRIVATE FOPID_VERSION="${PROJECT_VERSION}")
# The package's Python files beside the compiled module.
file(GLOB FOPID_PYTHON_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fopid/*.py)
foreach(python_file ${FOPID_PYTHON_FILES})
  get_filename_component(python_name ${python_file} NAME)
  configure_file(${python_file} ${FOPID_PYTHON_PACKAGE_DIR}/${python_name} COPYONLY)
endforeach()

# Installed where Debian's python3 finds it: /usr/lib/python3/dist-packages under the prefix /usr
# (a Debian package's place), lib/python3.X/dist-packages under any other prefix (/usr/local's is
# on Debian's sys.path). -DFOPID_PYTHON_INSTALL_DIR=... chooses another folder.
if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(FOPID_PYTHON_DEFAULT_DIR lib/python3/dist-packages)
else()
  set(FOPID_PYTHON_DEFAULT_DIR lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages)
endif()
set(FOPID_PYTHON_INSTALL_DIR ${FOPID_PYTHON_DEFAULT_DIR} CACHE PATH "Where cmake --install puts the fopid package")
install(TARGETS fopid_python LIBRARY DESTINATION ${FOPID_PYTHON_INSTALL_DIR}/fopid COMPONENT python)
install(FILES ${FOPID_PYTHON_FILES} DESTINATION ${FOPID_PYTHON_INSTALL_DIR}/fopid COMPONENT python)

# tests/python/ with pytest (Debian python3-pytest) against this build's module and program. A
# missing pytest, NumPy or SciPy fails the entry (python -m pytest exits non-zero): nothing skips.
if(FOPID_BUILD_TESTS)
  add_test(NAME python_module
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_SOURCE_DIR}/tests/python)
  set_tests_properties(python_module PROPERTIES TIMEOUT 600 LABELS python
                       ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;FOPID_TUNE=$<TARGET_FILE:fopid_tune>")
endif()
