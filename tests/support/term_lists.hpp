#pragma once
// Transfer functions written in the tests as flat lists of numbers, built at run time.
//
// Why not brace literals: GCC 12.2 (Debian 12.2.0-14) with AVX-512 (-march=native on this
// project's machine) and its SLP vectoriser stores some constant initialiser lists wrongly —
// std::vector<PowerTerm>{{1, 1}, {1, 0}} becomes four 1s, one vpbroadcastq for the whole list (the
// 0 is dropped); -O1, -mno-avx512f or -fno-tree-slp-vectorize do not have it. A function the
// optimiser may not specialise (noipa) reads the numbers from memory instead.
#include <initializer_list>
#include <vector>

#include "fopid/model/transfer_function.hpp"

namespace fopid::testing_support {

// {c0, p0, c1, p1, …} → {{c0, p0}, {c1, p1}, …}.
[[gnu::noipa]] inline std::vector<PowerTerm> terms(std::initializer_list<double> pairs) {
  std::vector<PowerTerm> out;
  for (const double* it = pairs.begin(); it + 1 < pairs.end(); it += 2) out.push_back({it[0], it[1]});
  return out;
}

[[gnu::noipa]] inline TransferFunction transfer(std::initializer_list<double> numerator,
                                                std::initializer_list<double> denominator, double delay_s) {
  return {terms(numerator), terms(denominator), delay_s};
}

}  // namespace fopid::testing_support
