# cmake -DFOPID_SOURCE_DIR=... -P check_layers.cmake
# The layer rule (docs/design.md): each layer of src/ and include/fopid/ may include its own
# headers and those of the layers below it, never one above. Run by the CTest test `layering`,
# so that, say, a model file that includes a tuning header fails the tests (and CI).
#   support ← model ← control ← sim ← analysis ← engine ← tuning ← outputs
set(layers support model control sim analysis engine tuning outputs)
if(NOT DEFINED FOPID_SOURCE_DIR)
  message(FATAL_ERROR "FOPID_SOURCE_DIR is not set")
endif()
set(violations "")
set(checked 0)
foreach(layer IN LISTS layers)
  list(FIND layers ${layer} rank)
  file(GLOB_RECURSE files ${FOPID_SOURCE_DIR}/src/${layer}/*.cpp ${FOPID_SOURCE_DIR}/src/${layer}/*.hpp
       ${FOPID_SOURCE_DIR}/src/${layer}/*.in ${FOPID_SOURCE_DIR}/include/fopid/${layer}/*.hpp)
  foreach(file IN LISTS files)
    math(EXPR checked "${checked} + 1")
    file(STRINGS ${file} includes REGEX "^[ \t]*#[ \t]*include[ \t]*[\"<]")
    foreach(line IN LISTS includes)
      # "fopid/<layer>/x.hpp" (public) or "<layer>/x.hpp" (internal, under src/).
      if(line MATCHES "[\"<](fopid/)?([a-z_]+)/[^\">]+[\">]")
        set(target ${CMAKE_MATCH_2})
        list(FIND layers ${target} target_rank)
        if(target_rank GREATER rank)
          file(RELATIVE_PATH relative ${FOPID_SOURCE_DIR} ${file})
          string(STRIP "${line}" line)
          string(APPEND violations "\n  ${relative} (${layer}) includes a ${target} header: ${line}")
        endif()
      endif()
    endforeach()
  endforeach()
endforeach()
if(checked EQUAL 0)
  message(FATAL_ERROR "no source file found under ${FOPID_SOURCE_DIR}/src")
endif()
if(violations)
  message(FATAL_ERROR "layer rule broken (a layer may include only itself and the layers below it: "
                      "${layers}):${violations}")
endif()
message(STATUS "layer rule holds in ${checked} files")
