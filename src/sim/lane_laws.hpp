#pragma once
// The control laws of the lock-step simulator, one type per structure (internal to src/sim/):
// what the FOPID is fed and how its output u becomes wheel torques (control_structure.hpp).
//
// Every type has the same shape, which is what LaneSimulation (simulate.cpp) needs of it:
//
//   Law(const ControllerSettings&, const Robot&);  // the robot without a torque limit
//   // The FOPID's input for this sample, from the measured pose q̂ (with θ̂'s sine and cosine)
//   // and its error ê = q_d − q̂ (θ wrapped); a reference to `measured_error` or to the law's own.
//   const ChannelLanes<W>& controller_error(const ReferencePoint&, const MeasuredPoseLanes<W>&,
//                                           const ChannelLanes<W>& measured_error);
//   // u of the same sample → unclipped torques, at the measured pose and the true v, ω of
//   // `state` (the law may keep what controller_error computed).
//   void torques(const ReferencePoint&, const MeasuredPoseLanes<W>&, const StateLanes<W>&,
//                const ChannelLanes<W>& u, double* tau_right, double* tau_left);
//
// The simulator picks one at compile time, beside the lane operator: no switch and no virtual
// call per sample. It clips the torques to each lane's actuator limit itself.
#include <cstddef>

#include "fopid/control/control_structure.hpp"
#include "fopid/control/controller.hpp"
#include "fopid/model/plant.hpp"
#include "fopid/model/robot.hpp"
#include "fopid/model/trajectory.hpp"
#include "sim/lane_operators.hpp"

namespace fopid::sim {

// The pose the controller sees, q̂ = q + n (the draw's noise), per lane: W values at each of x,
// y, theta, which are the true state's own arrays when the lanes have no pose noise.
template <std::size_t W>
struct MeasuredPoseLanes {
  const double* x;                    // m
  const double* y;                    // m
  const double* theta;                // rad
  double sin_theta[W], cos_theta[W];  // of theta
};

// docs/model.md §2: the FOPID on the pose error of c, acc = q_d'' + u, computed torque.
template <std::size_t W>
class PaperLaw {
 public:
  PaperLaw(const ControllerSettings& /*settings*/, const Robot& robot) : robot_(robot) {}

  const ChannelLanes<W>& controller_error(const ReferencePoint& /*ref*/, const MeasuredPoseLanes<W>& /*pose*/,
                                          const ChannelLanes<W>& measured_error) {
    return measured_error;
  }

  void torques(const ReferencePoint& ref, const MeasuredPoseLanes<W>& pose, const StateLanes<W>& state,
               const ChannelLanes<W>& u, double* tau_right, double* tau_left) {
#pragma omp simd
    for (std::size_t l = 0; l < W; ++l) {
      const WheelTorques tau = computed_torque(robot_, ref.ddq[0] + u[0][l], ref.ddq[1] + u[1][l],
                                               ref.ddq[2] + u[2][l], pose.cos_theta[l], pose.sin_theta[l],
                                               state.omega[l]);
      tau_right[l] = tau.right;
      tau_left[l] = tau.left;
    }
  }

 private:
  const Robot& robot_;
};

// docs/model.md §9: the FOPID on the offset point's error e_P (channels x, y; the θ channel is fed
// zeros and its output unused), a_P = P_d'' + u, exact linearisation of P.
template <std::size_t W>
class OffsetPointLaw {
 public:
  OffsetPointLaw(const ControllerSettings& settings, const Robot& robot)
      : robot_(robot), lookahead_m_(settings.lookahead_m) {
    for (std::size_t l = 0; l < W; ++l) error_[2][l] = 0.0;
  }

  const ChannelLanes<W>& controller_error(const ReferencePoint& ref, const MeasuredPoseLanes<W>& pose,
                                          const ChannelLanes<W>& /*measured_error*/) {
    reference_ = offset_point_reference(ref.q, ref.dq, ref.ddq, lookahead_m_);
    for (std::size_t l = 0; l < W; ++l) {
      error_[0][l] = reference_.x - (pose.x[l] + lookahead_m_ * pose.cos_theta[l]);
      error_[1][l] = reference_.y - (pose.y[l] + lookahead_m_ * pose.sin_theta[l]);
    }
    return error_;
  }

  void torques(const ReferencePoint& /*ref*/, const MeasuredPoseLanes<W>& pose, const StateLanes<W>& state,
               const ChannelLanes<W>& u, double* tau_right, double* tau_left) {
#pragma omp simd
    for (std::size_t l = 0; l < W; ++l) {
      const WheelTorques tau =
          offset_point_torque(robot_, lookahead_m_, reference_.ddx + u[0][l], reference_.ddy + u[1][l],
                              pose.cos_theta[l], pose.sin_theta[l], state.v[l], state.omega[l]);
      tau_right[l] = tau.right;
      tau_left[l] = tau.left;
    }
  }

 private:
  const Robot& robot_;
  double lookahead_m_;
  OffsetPointReference reference_{};
  ChannelLanes<W> error_;
};

}  // namespace fopid::sim
