#pragma once
// An exact frequency-response computation of a plant's loop, written in the tests independently
// of the library: L(jω) typed out per loop with std::complex (principal powers by std::pow, the
// dead time as std::exp(−jωL)), the crossover by bisection of |L| − 1 on a dense grid, the phase
// margin from the principal argument there, Ms and Mt as the maxima of |1/(1 + L)| and
// |L/(1 + L)| on the grid refined by ternary search.
#include <algorithm>
#include <cmath>
#include <complex>
#include <functional>
#include <numbers>

namespace fopid::testing_support {

using Complex = std::complex<double>;
using Loop = std::function<Complex(double)>;

inline Complex jw(double omega) { return {0.0, omega}; }

struct Reference {
  double crossover, phase_margin_deg, ms, mt;
};

// On [1e-5, top] at 4000 points a decade.
inline Reference exact(const Loop& L, double top) {
  const int n = static_cast<int>(4000 * std::log10(top / 1e-5));
  const auto omega_at = [&](int i) { return 1e-5 * std::pow(top / 1e-5, static_cast<double>(i) / n); };
  double crossover = 0.0;
  for (int i = n - 1; i >= 0; --i) {
    if (std::abs(L(omega_at(i))) >= 1.0 && std::abs(L(omega_at(i + 1))) < 1.0) {
      double lo = std::log(omega_at(i)), hi = std::log(omega_at(i + 1));
      for (int k = 0; k < 80; ++k) {
        const double mid = 0.5 * (lo + hi);
        (std::abs(L(std::exp(mid))) >= 1.0 ? lo : hi) = mid;
      }
      crossover = std::exp(0.5 * (lo + hi));
      break;
    }
  }
  double pm = 180.0 + std::arg(L(crossover)) * 180.0 / std::numbers::pi;
  if (pm > 180.0) pm -= 360.0;
  const auto peak = [&](const std::function<double(double)>& f) {
    int best = 0;
    for (int i = 0; i <= n; ++i) if (f(omega_at(i)) > f(omega_at(best))) best = i;
    double lo = std::log(omega_at(std::max(best - 1, 0))), hi = std::log(omega_at(std::min(best + 1, n)));
    for (int k = 0; k < 200; ++k) {
      const double a = lo + (hi - lo) / 3, b = hi - (hi - lo) / 3;
      (f(std::exp(a)) < f(std::exp(b)) ? lo : hi) = (f(std::exp(a)) < f(std::exp(b)) ? a : b);
    }
    return f(std::exp(0.5 * (lo + hi)));
  };
  const double ms = peak([&](double w) { return 1.0 / std::abs(1.0 + L(w)); });
  const double mt = peak([&](double w) { return std::abs(L(w) / (1.0 + L(w))); });
  return {crossover, pm, ms, mt};
}

}  // namespace fopid::testing_support
