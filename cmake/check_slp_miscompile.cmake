# GCC 12.2 with AVX-512 (-march=native on this machine's CPU) miscompiles a braced list of small
# aggregates: `std::vector<P>{{1, 1}, {1, 0}}` comes out as {1, 1}, {1, 1} at -O2 and -O3 (the
# basic-block "SLP" vectoriser merges the two stores wrongly). The transfer-function plants are
# built from such lists. This runs the smallest known reproducer with the build's own flags; if
# the compiler gets it wrong, basic-block vectorisation is turned off for the whole build (loop
# vectorisation, which the lock-step lanes rely on, stays on).
include(CheckCXXSourceRuns)

function(fopid_check_slp_miscompile native_flag)
  set(CMAKE_REQUIRED_FLAGS "-O2 ${native_flag}")
  check_cxx_source_runs([=[
#include <vector>
struct P { double c = 0, e = 0; };
// Out of line, so that the list is really built in memory and read back.
__attribute__((noinline)) int wrong(const std::vector<P>& v) {
  return (v[0].c == 1 && v[0].e == 1 && v[1].c == 1 && v[1].e == 0) ? 0 : 1;
}
int main() { return wrong(std::vector<P>{{1, 1}, {1, 0}}); }
]=] FOPID_BRACED_LIST_COMPILES_RIGHT)
  if(NOT FOPID_BRACED_LIST_COMPILES_RIGHT)
    message(STATUS "This compiler's basic-block vectoriser miscompiles braced lists with '${native_flag}': "
                   "building with -fno-tree-slp-vectorize")
    add_compile_options(-fno-tree-slp-vectorize)
  endif()
endfunction()
