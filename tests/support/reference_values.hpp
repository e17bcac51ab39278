#pragma once
// Values that a wrong implementation gets wrong, computed outside the tool, shared by every test
// that checks them (one table, not one copy a test).
//
// The loop margins of docs/model.md §10 to four digits, from the second implementation
// tests/independent/loop_margins.py (§10's formulas written out in Python; CTest
// independent_loop_margins checks `fopid_tune analyze` against it to 1e-6). Four digits at a
// tolerance of 1e-3 relative: a wrong crossover, phase or hold fails, rounding does not.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "fopid/control/gains.hpp"

namespace fopid::testing_support {

struct DomainMargins {
  double crossover_rad_s, phase_margin_deg, max_sensitivity;
};
struct ReferenceMargins {
  Gains gains;
  DomainMargins continuous, discrete;
};

// The paper's Table 1 optimum, the unlimited optimum of the box (docs/model.md §6, to the digits
// §10 gives) and the offset point's untuned gains (§9).
inline const ReferenceMargins kPaperGainsMargins{
    {5.7632, 0.005596, 3.296, 0.893, 0.394}, {3.237, 16.84, 3.436}, {3.245, 5.804, 9.955}};
inline const ReferenceMargins kOptimumMargins{
    {20, 5, 9.51, 0, 0.672}, {7.287, 36.30, 1.640}, {7.409, 6.273, 9.541}};
inline const ReferenceMargins kOffsetPointUntunedMargins{
    {4, 0.5, 4, 0.9, 0.8}, {3.575, 54.34, 1.167}, {3.651, 37.18, 1.726}};

inline constexpr double kReferenceTolerance = 1e-3;  // relative, for four-digit values

// |actual − reference| <= 1e-3 |reference|.
inline ::testing::AssertionResult near_reference(double actual, double reference) {
  if (std::abs(actual - reference) <= kReferenceTolerance * std::abs(reference)) {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure() << actual << " is not within " << kReferenceTolerance
                                       << " relative of the reference " << reference;
}

// EXPECTs that `crossover`, `phase_margin` and `max_sensitivity` are the reference's.
inline void expect_reference_margins(double crossover, double phase_margin, double max_sensitivity,
                                     const DomainMargins& reference, const std::string& what) {
  EXPECT_TRUE(near_reference(crossover, reference.crossover_rad_s)) << what << ": crossover";
  EXPECT_TRUE(near_reference(phase_margin, reference.phase_margin_deg)) << what << ": phase margin";
  EXPECT_TRUE(near_reference(max_sensitivity, reference.max_sensitivity)) << what << ": Ms";
}

// E8 (docs/errata.md): the paper's law on a straight line drifts at σ = m d v / I whatever the
// gains; the default robot at 0.1 m/s. The probe's Theil–Sen fit measures it to 2e-5 relative
// over 3600 s (docs/model.md §10): 1e-3 fails a wrong fit, window or envelope.
inline constexpr double kLineDriftRatePerS = 0.65 * 0.01 * 0.1 / 0.36;

// The paper's five scenarios at the default settings (IAE, full-memory GL, no torque limit), from
// the independent model tests/independent/fopid_model.py (docs/model.md written out in Python),
// which agrees with the tool to 1e-13 on every scenario: the costs of the paper's Table 1 optimum
// (docs/model.md §6's 31.35) and of its initial point (§5's 6770.72, every scenario diverging).
inline constexpr double kPaperGainsCost = 31.348213532049733;
inline constexpr double kInitialPointCost = 6770.718913261234;
inline constexpr double kIndependentTolerance = 1e-9;  // relative, two implementations of one model

// The main job, `fopid_tune --scenario all --budget 4000 --seed 1`: the cost its EA reaches
// (results/table1.json), to be met within 0.1 %.
inline constexpr double kMainJobOptimumCost = 12.32467;

}  // namespace fopid::testing_support
