#pragma once
// Reference trajectories (docs/model.md §4), each with analytic q_d, q_d', q_d'' (q = [x, y, θ]).
//
// The heading of a reference is the direction of its velocity, θ_d = atan2(y_d', x_d'), kept
// continuous in time: circle and segments give it in closed form; the lemniscate's is unwrapped
// sample by sample (sample_reference).
#include <array>
#include <string>
#include <variant>
#include <vector>

namespace fopid {

struct Pose {
  double x = 0.0;      // m
  double y = 0.0;      // m
  double theta = 0.0;  // rad
  bool operator==(const Pose&) const = default;
};

// x_d = cx + R cos(ω t + φ), y_d = cy + R sin(ω t + φ); heading φ + ω t ± π/2.
struct CircleReference {
  double center_x_m = 1.0;
  double center_y_m = 0.0;
  double radius_m = 1.0;
  double rate_rad_s = 0.1;  // ω ≠ 0; its sign is the direction of travel
  double phase_rad = 0.0;
  bool operator==(const CircleReference&) const = default;
};

// Figure eight: x_d = cx + Ax sin(2π t / P), y_d = cy + Ay sin(4π t / P).
struct LemniscateReference {
  double center_x_m = 0.75;
  double center_y_m = 0.0;
  double amplitude_x_m = 0.75;
  double amplitude_y_m = 0.75;
  double period_s = 50.0;
  bool operator==(const LemniscateReference&) const = default;
};

// A unicycle driven by piecewise-constant (v, ω). At a knot the new segment applies; after the
// last segment the reference goes on with the last (v, ω).
struct Segment {
  double v_m_s = 0.0;
  double omega_rad_s = 0.0;
  double duration_s = 0.0;
  bool operator==(const Segment&) const = default;
};
struct SegmentReference {
  Pose start;
  std::vector<Segment> segments;  // at least one
  bool operator==(const SegmentReference&) const = default;
};

using Reference = std::variant<CircleReference, LemniscateReference, SegmentReference>;

std::string reference_type_name(const Reference& reference);  // "circle", "lemniscate", "segments"

struct ReferencePoint {
  std::array<double, 3> q{};    // x_d, y_d, θ_d
  std::array<double, 3> dq{};   // first time derivatives
  std::array<double, 3> ddq{};  // second time derivatives
};

// q_d, q_d', q_d'' at time t >= 0. The lemniscate's heading is returned in (−π, π].
ReferencePoint evaluate_reference(const Reference& reference, double t);

// The reference at t_k = k T0, k = 0 … count−1, with the heading made continuous.
std::vector<ReferencePoint> sample_reference(const Reference& reference, double sample_time_s,
                                             std::size_t count);

}  // namespace fopid
