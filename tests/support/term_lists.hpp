#pragma once
// Transfer functions written in the tests as flat lists of numbers, built at run time.
//
// Why not brace literals: GCC 12.2 (Debian 12.2.0-14) with AVX-512 (-march=native on this
// project's machine) and its SLP vectoriser stores some constant initialiser lists wrongly —
// std::vector<PowerTerm>{{1, 1}, {1, 0}} becomes four 1s, one vpbroadcastq for the whole list (the
// 0 is dropped); -O1, -mno-avx512f or -fno-tree-slp-vectorize do not have it. A function the
// optimiser may not specialise (noipa) reads the numbers from memory instead.
#include <cstddef>
#include <initializer_list>
#include <vector>

#include "fopid/model/transfer_function.hpp"

// GCC: not inlined, not specialised for its arguments; clang (which has no such bug) knows only
// noinline.
#if defined(__clang__)
#define FOPID_OPAQUE_TO_THE_OPTIMISER __attribute__((noinline))
#else
#define FOPID_OPAQUE_TO_THE_OPTIMISER __attribute__((noipa))
#endif

namespace fopid::testing_support {

// {c0, p0, c1, p1, …} → {{c0, p0}, {c1, p1}, …}.
FOPID_OPAQUE_TO_THE_OPTIMISER inline std::vector<PowerTerm> terms(std::initializer_list<double> pairs) {
  std::vector<PowerTerm> out;
  const double* values = pairs.begin();  // null for an empty list: indices only
  for (std::size_t i = 0; i + 1 < pairs.size(); i += 2) out.push_back({values[i], values[i + 1]});
  return out;
}

FOPID_OPAQUE_TO_THE_OPTIMISER inline TransferFunction transfer(std::initializer_list<double> numerator,
                                                std::initializer_list<double> denominator, double delay_s) {
  return {terms(numerator), terms(denominator), delay_s};
}

}  // namespace fopid::testing_support
