#pragma once
// Which control law turns the FOPID's output into wheel torques (docs/model.md §2 and §9).
//
//  * paper         the paper's computed-torque law on the axle point c (docs/model.md §2): three
//                  channels x, y, θ, acc = q_d'' + u, torques by Sᵀ-projection. It leaves
//                  m d v ω uncancelled, and on a straight line the lateral error grows like
//                  e^{(m d v / I) t} for any gains (erratum E8).
//  * offset_point  exact linearisation of the point P = (x + l cosθ, y + l sinθ) a look-ahead l
//                  ahead of the axle (docs/model.md §9): two channels (P's x and y), a_P = P_d'' + u,
//                  and torques from the nominal dynamics that cancel every term, so that P'' = a_P
//                  exactly on the nominal robot; the heading is internal and settles for forward
//                  motion.
//
// The formulas of the offset point, as implemented (the inline functions below; the simulator's
// lanes and OffsetPointController call these):
//   P_d   = (x_d + l cosθ_d, y_d + l sinθ_d)
//   P_d'' = (x_d'' − l (θ_d'' sinθ_d + θ_d'² cosθ_d),  y_d'' + l (θ_d'' cosθ_d − θ_d'² sinθ_d))
//   e_P   = P_d − (x + l cosθ, y + l sinθ)
//   v'_cmd = cosθ a_x + sinθ a_y + l ω²,   ω'_cmd = (−sinθ a_x + cosθ a_y − v ω) / l
//   F = m (v'_cmd + d ω²),   N = I ω'_cmd − m d v ω,   τR,L = (r/2)(F ± N/L), clipped to ±tau_max.
#include <array>
#include <cmath>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "fopid/control/wheel_torques.hpp"
#include "fopid/model/robot.hpp"

namespace fopid {

enum class ControlStructure { paper, offset_point };

std::string_view to_string(ControlStructure structure);
// Throws InputError prefixed by `where`: "<where> = "x": unknown controller (expected one of:
// paper, offset_point)".
ControlStructure control_structure_from_string(const std::string& name, const std::string& where);
const std::vector<std::string>& control_structure_names();

struct ControllerSettings {
  ControlStructure structure = ControlStructure::paper;
  double lookahead_m = 0.2;  // l of the offset point, m; > 0 and finite (checked for either law)

  // Throws InputError "ControllerSettings::lookahead_m = 0: must be a finite number > 0".
  void validate() const;
  // {"type": "paper" | "offset_point", "lookahead_m": l}
  nlohmann::json to_json() const;
  // The inverse of to_json; a missing object (older files) is the paper's law. Throws InputError
  // prefixed by `where` for a bad type or look-ahead.
  static ControllerSettings from_json(const nlohmann::json& j, const std::string& where);
  bool operator==(const ControllerSettings&) const = default;
};

// The offset point's reference P_d and its acceleration P_d'' from the reference's q_d, q_d',
// q_d'' (x, y, θ each).
struct OffsetPointReference {
  double x, y;      // P_d, m
  double ddx, ddy;  // P_d'', m/s²
};
inline OffsetPointReference offset_point_reference(const std::array<double, 3>& q,
                                                   const std::array<double, 3>& dq,
                                                   const std::array<double, 3>& ddq, double lookahead_m) {
  const double c = std::cos(q[2]);
  const double s = std::sin(q[2]);
  const double l = lookahead_m;
  const double w2 = dq[2] * dq[2];
  return {q[0] + l * c, q[1] + l * s, ddq[0] - l * (ddq[2] * s + w2 * c), ddq[1] + l * (ddq[2] * c - w2 * s)};
}

// The offset point's torques for the commanded acceleration (a_x, a_y) of P at heading
// (cos θ, sin θ), speed v and yaw rate ω, clipped to ±tau_max if the robot has one. Inline so
// that the lock-step simulator vectorises it across candidates.
inline WheelTorques offset_point_torque(const Robot& robot, double lookahead_m, double acc_x, double acc_y,
                                        double cos_theta, double sin_theta, double v, double omega) {
  const double m = robot.mass_kg;
  const double d = robot.cg_offset_m;
  const double v_dot = cos_theta * acc_x + sin_theta * acc_y + lookahead_m * omega * omega;
  const double omega_dot = (-sin_theta * acc_x + cos_theta * acc_y - v * omega) / lookahead_m;
  const double force = m * (v_dot + d * omega * omega);
  const double moment = robot.inertia_kg_m2 * omega_dot - m * d * v * omega;
  return wheel_torques(robot, force, moment);
}

}  // namespace fopid
