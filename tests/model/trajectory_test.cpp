// Reference trajectories: analytic derivatives, continuity (docs/model.md §4).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "fopid/model/scenario.hpp"
#include "fopid/model/trajectory.hpp"
#include "fopid/support/angles.hpp"

namespace fopid {
namespace {

// Central differences of q and q' against the analytic q' and q'' at many times.
void expect_derivatives_match(const Reference& ref, double t_end, double skip_near_knots_of = -1) {
  const double h = 1e-5;
  for (double t = 0.37; t < t_end; t += 1.13) {
    if (skip_near_knots_of > 0 && std::fmod(t, skip_near_knots_of) < 2 * h) continue;
    const ReferencePoint p = evaluate_reference(ref, t);
    const ReferencePoint a = evaluate_reference(ref, t - h);
    const ReferencePoint b = evaluate_reference(ref, t + h);
    for (int c = 0; c < 3; ++c) {
      const double dq = (c == 2 ? wrap_angle(b.q[c] - a.q[c]) : b.q[c] - a.q[c]) / (2 * h);
      EXPECT_NEAR(p.dq[c], dq, 1e-7) << reference_type_name(ref) << " t=" << t << " channel " << c;
      EXPECT_NEAR(p.ddq[c], (b.dq[c] - a.dq[c]) / (2 * h), 1e-6)
          << reference_type_name(ref) << " t=" << t << " channel " << c;
    }
    // The heading is the direction of the velocity.
    EXPECT_NEAR(wrap_angle(p.q[2] - std::atan2(p.dq[1], p.dq[0])), 0.0, 1e-12);
  }
}

TEST(Trajectory, CircleDerivativesAndPaperValues) {
  const Reference ref = CircleReference{};
  expect_derivatives_match(ref, 63);
  const ReferencePoint p0 = evaluate_reference(ref, 0);
  EXPECT_DOUBLE_EQ(p0.q[0], 2.0);
  EXPECT_DOUBLE_EQ(p0.q[1], 0.0);
  EXPECT_DOUBLE_EQ(p0.q[2], std::numbers::pi / 2);  // θ_d = π/2 + t/10
  EXPECT_DOUBLE_EQ(evaluate_reference(ref, 10).q[2], std::numbers::pi / 2 + 1.0);
  EXPECT_NEAR(std::hypot(p0.dq[0], p0.dq[1]), 0.1, 1e-15);  // v = 0.1 m/s
}

TEST(Trajectory, LemniscateDerivativesAndTangentHeading) {
  const Reference ref = LemniscateReference{};
  expect_derivatives_match(ref, 50);
  // At t = 0 the tangent is (0.75·2π/50, 0.75·4π/50): heading atan 2 (errata E4 in docs/errata.md).
  EXPECT_NEAR(evaluate_reference(ref, 0).q[2], std::atan(2.0), 1e-15);
}

TEST(Trajectory, SampledLemniscateHeadingIsContinuous) {
  const auto samples = sample_reference(LemniscateReference{}, 0.1, 500);
  for (std::size_t k = 1; k < samples.size(); ++k) {
    EXPECT_LT(std::abs(samples[k].q[2] - samples[k - 1].q[2]), 0.1) << k;
  }
}

TEST(Trajectory, SegmentDerivativesAndContinuityAtKnots) {
  const Scenario s = builtin_scenario("s_shape");
  const auto& segments = std::get<SegmentReference>(s.reference);
  double knot = 0.0;
  for (std::size_t i = 0; i + 1 < segments.segments.size(); ++i) {
    knot += segments.segments[i].duration_s;
    const ReferencePoint before = evaluate_reference(s.reference, knot - 1e-9);
    const ReferencePoint at = evaluate_reference(s.reference, knot);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(before.q[c], at.q[c], 1e-9) << "knot " << i << " channel " << c;
    // At a knot the new segment applies.
    EXPECT_EQ(at.dq[2], segments.segments[i + 1].omega_rad_s);
  }
  EXPECT_NEAR(knot + segments.segments.back().duration_s, 50 + 20 * std::numbers::pi, 1e-12);
  // Inside the segments the derivatives are analytic.
  for (double t : {3.0, 12.0, 20.0, 35.0, 60.0, 80.0, 100.0, 112.5}) {
    const double h = 1e-6;
    const ReferencePoint p = evaluate_reference(s.reference, t);
    const ReferencePoint a = evaluate_reference(s.reference, t - h);
    const ReferencePoint b = evaluate_reference(s.reference, t + h);
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(p.dq[c], (b.q[c] - a.q[c]) / (2 * h), 1e-7) << t;
      EXPECT_NEAR(p.ddq[c], (b.dq[c] - a.dq[c]) / (2 * h), 1e-6) << t;
    }
  }
}

TEST(Trajectory, SShapeEndsWhereFourQuarterTurnsLeadAndContinues) {
  const Scenario s = builtin_scenario("s_shape");
  const double end = 50 + 20 * std::numbers::pi;
  const ReferencePoint last = evaluate_reference(s.reference, end);
  // Two left and two right quarter turns: the heading is back to 0.
  EXPECT_NEAR(last.q[2], 0.0, 1e-12);
  // After the last segment the reference goes on with its (v, ω) = (0.1, 0).
  const ReferencePoint later = evaluate_reference(s.reference, end + 1.0);
  EXPECT_NEAR(later.q[0] - last.q[0], 0.1, 1e-12);
  EXPECT_NEAR(later.q[1], last.q[1], 1e-12);
}

TEST(Trajectory, LineIsStraightAtConstantSpeed) {
  const Scenario s = builtin_scenario("line");
  const ReferencePoint p = evaluate_reference(s.reference, 30);
  EXPECT_NEAR(p.q[0], 1.9 + 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(p.q[1], 0.9);
  EXPECT_EQ(p.ddq[0], 0.0);
  EXPECT_EQ(p.ddq[1], 0.0);
}

}  // namespace
}  // namespace fopid
