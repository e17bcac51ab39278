#include "fopid/sim/siso_scenario.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdint>
#include <stdexcept>
#include <utility>

// GCC 12 reports -Wmaybe-uninitialized inside its own AVX-512 intrinsics as Eigen's eigenvalue
// solver instantiates them with -march=native (a false positive in the compiler's headers).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <Eigen/Eigenvalues>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

#include "fopid/control/convolution_quadrature.hpp"
#include "fopid/support/errors.hpp"
#include "support/text.hpp"

namespace fopid {

std::string_view to_string(SisoTask task) {
  switch (task) {
    case SisoTask::setpoint: return "setpoint";
    case SisoTask::load: return "load";
  }
  throw std::logic_error("unknown SisoTask");
}

const std::vector<std::string>& siso_task_names() {
  static const std::vector<std::string> names = {"setpoint", "load"};
  return names;
}

SisoTask siso_task_from_string(const std::string& name, const std::string& where) {
  if (name == "setpoint") return SisoTask::setpoint;
  if (name == "load") return SisoTask::load;
  throw InputError(where + " = \"" + name + "\": unknown task (expected one of: setpoint, load)");
}

double plant_time_scale_s(const TransferFunction& plant) {
  const auto& terms = plant.denominator;
  const PowerTerm& low = *std::min_element(terms.begin(), terms.end(), [](const PowerTerm& a, const PowerTerm& b) {
    return a.exponent < b.exponent;
  });
  double dynamics = 0.0;
  for (const PowerTerm& t : terms) {
    if (t.exponent > low.exponent) {
      dynamics = std::max(dynamics, std::pow(std::fabs(t.coefficient / low.coefficient), 1.0 / (t.exponent - low.exponent)));
    }
  }
  const double scale = dynamics + plant.delay_s;
  return std::isfinite(scale) && scale > 0 ? scale : 1.0;
}

namespace {

// x is a whole multiple of h (to 1e-9 of the larger): the multiple, else nullopt.
std::optional<std::size_t> whole_steps(double x, double h) {
  const double ratio = x / h;
  const double whole = std::round(ratio);
  if (!(std::fabs(ratio - whole) <= 1e-9 * std::max(1.0, ratio)) || whole > 1e15) return std::nullopt;
  return static_cast<std::size_t>(whole);
}

void check_step_count(double steps, const std::string& what) {
  if (steps > static_cast<double>(kMaxSisoSteps)) {
    throw InputError(what + " give " + std::to_string(static_cast<std::uint64_t>(std::ceil(steps))) + " steps: must be at most " +
                     std::to_string(kMaxSisoSteps) + " (the full-memory sums cost the square of the steps)");
  }
}

}  // namespace

double default_horizon_s(const TransferFunction& plant) { return kDefaultHorizonTimeScales * plant_time_scale_s(plant); }

SisoTiming siso_timing(const TransferFunction& plant, std::optional<double> horizon_s, std::optional<double> sample_time_s) {
  if (horizon_s && !(std::isfinite(*horizon_s) && *horizon_s > 0)) {
    throw InputError("SisoTiming::horizon_s = " + format_double(*horizon_s) + ": must be a finite number > 0");
  }
  if (sample_time_s && !(std::isfinite(*sample_time_s) && *sample_time_s > 0)) {
    throw InputError("SisoTiming::sample_time_s = " + format_double(*sample_time_s) + ": must be a finite number > 0");
  }
  const double horizon = horizon_s.value_or(default_horizon_s(plant));
  const double L = plant.delay_s;
  SisoTiming t;
  if (sample_time_s) {
    t.sample_time_s = *sample_time_s;
    if (!whole_steps(L, t.sample_time_s)) {
      throw InputError("SisoTiming::sample_time_s = " + format_double(t.sample_time_s) + ": the dead time " + format_double(L) +
                       " s must be a whole number of steps");
    }
  } else {
    t.sample_time_s = horizon / static_cast<double>(kDefaultSisoSteps);
    if (L > 0) {
      const double per_delay = std::ceil(L / t.sample_time_s - 1e-9);
      check_step_count(per_delay * horizon / L, "the dead time " + format_double(L) + " s and SisoTiming::horizon_s = " +
                                                    format_double(horizon) + " (steps of L/m)");
      t.sample_time_s = L / per_delay;
    }
  }
  const double steps = horizon / t.sample_time_s;
  check_step_count(steps, "SisoTiming::horizon_s = " + format_double(horizon) + " and SisoTiming::sample_time_s = " + format_double(t.sample_time_s));
  if (horizon_s && sample_time_s) {
    const auto whole = whole_steps(horizon, t.sample_time_s);
    if (!whole) {
      throw InputError("SisoTiming::horizon_s = " + format_double(horizon) + ": must be a whole number of steps of SisoTiming::sample_time_s = " +
                       format_double(t.sample_time_s));
    }
    t.steps = *whole;
  } else {
    t.steps = static_cast<std::size_t>(std::ceil(steps - 1e-9));
  }
  t.steps = std::max<std::size_t>(t.steps, 1);
  return t;
}

std::size_t SisoScenario::delay_steps() const {
  return static_cast<std::size_t>(std::round(plant.transfer.delay_s / timing.sample_time_s));
}

void SisoScenario::validate(const std::string& where) const {
  plant.validate(where);
  const double h = timing.sample_time_s;
  if (!(std::isfinite(h) && h > 0)) {
    throw InputError(where + ": sample_time_s = " + format_double(h) + ": must be a finite number > 0");
  }
  if (!whole_steps(plant.transfer.delay_s, h)) {
    throw InputError(where + ": sample_time_s = " + format_double(h) + ": the dead time " +
                     format_double(plant.transfer.delay_s) + " s must be a whole number of steps");
  }
  if (timing.steps < 1 || timing.steps > kMaxSisoSteps) {
    throw InputError(where + ": steps = " + std::to_string(timing.steps) + ": must be in [1, " +
                     std::to_string(kMaxSisoSteps) + "]");
  }
}

SisoScenario make_siso_scenario(SisoPlant plant, SisoTask task, std::optional<double> horizon_s,
                                std::optional<double> sample_time_s) {
  SisoScenario s;
  s.timing = siso_timing(plant.transfer, horizon_s, sample_time_s);
  s.plant = std::move(plant);
  s.task = task;
  return s;
}

namespace {

using Complex = std::complex<double>;

// The weights of Σ c s^p at step h, `samples` taps at most (a finite stencil for whole exponents).
std::vector<double> polynomial_weights(const std::vector<PowerTerm>& terms, double h, std::size_t samples) {
  std::size_t length = 1;
  for (const PowerTerm& t : terms) length = std::max(length, bdf2_stencil_length(t.exponent, samples));
  std::vector<double> out(length, 0.0);
  for (const PowerTerm& t : terms) {
    const std::vector<double> w = bdf2_operator_weights(t.exponent, h, bdf2_stencil_length(t.exponent, samples));
    for (std::size_t k = 0; k < w.size(); ++k) out[k] += t.coefficient * w[k];
  }
  return out;
}

// A real factor of a polynomial with whole exponents: s + c1 or s² + c1 s + c2 (monic), as terms.
using Factor = std::vector<PowerTerm>;

struct Factored {
  double leading = 1.0;             // the coefficient of the highest power
  std::vector<Factor> quadratics;   // complex pairs first, then pairs of real roots
  std::vector<Factor> linears;      // at most one
};

// The roots of a polynomial with whole exponents (s = 0 roots exact), paired into real factors
// so that the factors' shapes depend on the degree alone: ⌊d/2⌋ quadratics and one linear if d
// is odd.
Factored factor(const std::vector<PowerTerm>& terms) {
  int degree = 0, zeros = 1000;
  for (const PowerTerm& t : terms) {
    degree = std::max(degree, static_cast<int>(t.exponent));
    zeros = std::min(zeros, static_cast<int>(t.exponent));
  }
  std::vector<double> c(static_cast<std::size_t>(degree - zeros) + 1, 0.0);  // c[k]: s^(k + zeros)
  for (const PowerTerm& t : terms) c[static_cast<std::size_t>(t.exponent) - static_cast<std::size_t>(zeros)] += t.coefficient;
  Factored f;
  f.leading = c.back();
  std::vector<double> real_roots(static_cast<std::size_t>(zeros), 0.0);
  std::vector<Complex> upper_roots;  // one of each conjugate pair
  const auto d = static_cast<Eigen::Index>(c.size()) - 1;
  if (d == 1) {
    real_roots.push_back(-c[0] / c[1]);
  } else if (d > 1) {
    Eigen::MatrixXd companion = Eigen::MatrixXd::Zero(d, d);
    for (Eigen::Index i = 1; i < d; ++i) companion(i, i - 1) = 1.0;
    for (Eigen::Index i = 0; i < d; ++i) companion(i, d - 1) = -c[static_cast<std::size_t>(i)] / c.back();
    const Eigen::EigenSolver<Eigen::MatrixXd> solver(companion, false);
    if (solver.info() != Eigen::Success) {
      throw InputError("plant scenario: the roots of a polynomial of the plant did not converge (its coefficients "
                       "span too many orders of magnitude to factor it)");
    }
    for (Eigen::Index i = 0; i < d; ++i) {
      const Complex r = solver.eigenvalues()[i];
      if (r.imag() == 0.0) {
        real_roots.push_back(r.real());
      } else if (r.imag() > 0.0) {
        upper_roots.push_back(r);
      }
    }
  }
  const auto by_value = [](Complex a, Complex b) { return a.real() != b.real() ? a.real() < b.real() : a.imag() < b.imag(); };
  std::sort(upper_roots.begin(), upper_roots.end(), by_value);
  std::sort(real_roots.begin(), real_roots.end());
  if (2 * upper_roots.size() + real_roots.size() != static_cast<std::size_t>(degree)) {
    throw std::logic_error("factor: the roots do not come in conjugate pairs");
  }
  for (const Complex& r : upper_roots) f.quadratics.push_back({{1.0, 2.0}, {-2.0 * r.real(), 1.0}, {std::norm(r), 0.0}});
  std::size_t i = 0;
  for (; i + 1 < real_roots.size(); i += 2) {
    const double a = real_roots[i], b = real_roots[i + 1];
    f.quadratics.push_back({{1.0, 2.0}, {-(a + b), 1.0}, {a * b, 0.0}});
  }
  if (i < real_roots.size()) f.linears.push_back({{1.0, 1.0}, {-real_roots[i], 0.0}});
  return f;
}

// Sections of a plant with whole exponents: one per denominator factor, each with the numerator
// factors it can hold (a quadratic two roots, a linear one), the gain on the first.
std::vector<std::pair<Factor, Factor>> integer_sections(const TransferFunction& g, double& gain) {
  const Factored den = factor(g.denominator);
  const Factored num = factor(g.numerator);
  gain = num.leading / den.leading;
  std::vector<std::pair<Factor, Factor>> sections;  // (numerator, denominator)
  for (const Factor& q : den.quadratics) sections.push_back({{{1.0, 0.0}}, q});
  for (const Factor& l : den.linears) sections.push_back({{{1.0, 0.0}}, l});
  if (sections.empty()) sections.push_back({{{1.0, 0.0}}, {{1.0, 0.0}}});  // a static gain
  // Proper: ⌊p/2⌋ <= ⌊n/2⌋, so every numerator quadratic finds a denominator quadratic.
  std::size_t next = 0;
  for (const Factor& q : num.quadratics) sections[next++].first = q;
  for (const Factor& l : num.linears) {
    // The denominator's linear section if it is free, else the next quadratic without a numerator.
    const bool linear_free = !den.linears.empty();
    sections[linear_free ? sections.size() - 1 : next++].first = l;
  }
  return sections;
}

}  // namespace

CompiledSisoScenario::CompiledSisoScenario(SisoScenario scenario) : scenario_(std::move(scenario)) {
  scenario_.validate("plant scenario");
  delay_steps_ = scenario_.delay_steps();
  const TransferFunction& g = scenario_.plant.transfer;
  const double h = sample_time_s();
  const std::size_t n = samples();
  if (g.integer_order()) {
    double gain = 1.0;
    for (const auto& [numerator, denominator] : integer_sections(g, gain)) {
      sections_.push_back({polynomial_weights(numerator, h, n), polynomial_weights(denominator, h, n)});
    }
    for (double& w : sections_.front().input) w *= gain;
  } else if (!integer_order(g.denominator)) {
    sections_.push_back({polynomial_weights(g.numerator, h, n), polynomial_weights(g.denominator, h, n)});
  } else {
    // A fractional numerator over a denominator with whole exponents: the denominator's sections
    // (monic), then the numerator (over the denominator's leading coefficient) as one more.
    TransferFunction denominator_only{{{1.0, 0.0}}, g.denominator, 0.0};
    double gain = 1.0;
    for (const auto& [numerator, denominator] : integer_sections(denominator_only, gain)) {
      sections_.push_back({polynomial_weights(numerator, h, n), polynomial_weights(denominator, h, n)});
    }
    sections_.push_back({polynomial_weights(g.numerator, h, n), {1.0}});
    for (double& w : sections_.back().input) w *= gain;
  }
  for (const PlantSection& s : sections_) {
    double scale = 0.0;
    for (double w : s.output) scale = std::max(scale, std::fabs(w));
    if (!(std::fabs(s.output[0]) > 1e-12 * scale) || !std::isfinite(scale)) {
      throw InputError("plant scenario: SisoTiming::sample_time_s = " + format_double(h) +
                       ": the discrete plant is singular (its denominator vanishes at s = 3/(2h) = " +
                       format_double(1.5 / h) + ", an unstable pole there): choose another step");
    }
  }
}

double CompiledSisoScenario::reference(std::size_t n) const {
  if (scenario_.task != SisoTask::setpoint) return 0.0;
  return n == 0 ? 0.5 : 1.0;
}

double CompiledSisoScenario::load(std::size_t n) const {
  if (scenario_.task != SisoTask::load) return 0.0;
  return n == 0 ? 0.5 : 1.0;
}

}  // namespace fopid
