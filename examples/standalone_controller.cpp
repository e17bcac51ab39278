// The library's controller on its own: one sample in, wheel torques out, as a robot's control
// loop would call it. Here fopid::Plant stands in for the real robot; on hardware the state
// would come from odometry and the torques would go to the motor drivers.
//
//   standalone_controller [--offset-point] [GAINS.json]
//       GAINS.json: default the paper's gains (with --offset-point: (4, 0.5, 4, 0.9, 0.8));
//       e.g. a file written by fopid_tune --export.
//       --offset-point: the offset-point law (docs/model.md §9, look-ahead 0.2 m) instead of the
//       paper's computed torque: the FOPID on the error of a point 0.2 m ahead of the axle.
//
// The robot starts 10 cm beside a straight reference line, turned by 0.3 rad and at rest; the
// reference moves along x at 0.1 m/s. Exit status 0 if after 40 s the robot keeps pace with the
// reference (|e_x| < 1 cm), has its heading (|e_θ| < 0.02 rad) and has removed at least half of
// its lateral offset (|e_y| < 5 cm); 1 otherwise; 2 for a bad gains file. (With the paper's law
// the θ channel steers to the path's tangent, not towards the path, so on a straight line what
// is left of the lateral offset after the transient is not corrected further, and it grows
// slowly, erratum E8: see docs/stability.md. The offset point
// steers towards the path: with it the lateral offset must be below 1 cm after 40 s.)
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>

#include <fopid/support/angles.hpp>
#include <fopid/control/control_structure.hpp>
#include <fopid/control/controller.hpp>
#include <fopid/support/errors.hpp>
#include <fopid/control/gains.hpp>
#include <fopid/model/plant.hpp>
#include <fopid/model/robot.hpp>
#include <fopid/tuning/paper_problem.hpp>

int main(int argc, char** argv) {
  fopid::Gains gains = fopid::paper_optimal_gains();
  int first = 1;
  const bool offset_point = argc > 1 && std::strcmp(argv[1], "--offset-point") == 0;
  if (offset_point) {
    ++first;
    // The paper's gains were tuned for its own law and diverge under this one (docs/model.md §9):
    // untuned gains that hold the line.
    gains = fopid::Gains{4, 0.5, 4, 0.9, 0.8};
  }
  const double lookahead = 0.2;  // m, the offset point's l
  try {
    if (argc > first) gains = fopid::parse_gains(argv[first], "GAINS.json");
  } catch (const fopid::InputError& e) {
    std::fprintf(stderr, "standalone_controller: %s\n", e.what());
    return 2;
  }
  const fopid::Robot robot;        // the paper's robot (m = 0.65 kg, r = 3.3 cm, ...)
  const double T0 = 0.1;           // s, the controller's sample period
  const int substeps = 10;         // RK4 steps of the stand-in robot per sample
  const std::size_t samples = 600; // 60 s
  const double speed = 0.1;        // m/s along the reference line y = 0

  // Full-memory Grünwald–Letnikov operators (the default); the history for `samples` steps is
  // allocated here, once.
  fopid::FopidController controller(robot, gains, T0, fopid::FractionalSettings{}, samples);
  const fopid::Plant plant(robot);
  fopid::RobotState state{0.0, 0.1, 0.3, 0.0, 0.0};  // x, y (m), θ (rad), v (m/s), ω (rad/s)

  std::array<double, 3> error{};
  std::array<double, 3> worst{};  // largest |e_x|, |e_y|, |e_θ| after 40 s
  std::printf("   t (s)   e_x (m)   e_y (m)  e_θ (rad)   τR (N m)   τL (N m)\n");
  for (std::size_t k = 0; k < samples; ++k) {
    const double t = static_cast<double>(k) * T0;
    // The reference at this sample: position, heading and acceleration q_d''.
    const std::array<double, 3> reference = {speed * t, 0.0, 0.0};
    const std::array<double, 3> reference_acceleration = {0.0, 0.0, 0.0};
    error = {reference[0] - state.x, reference[1] - state.y, fopid::wrap_angle(reference[2] - state.theta)};

    // One sample in, torques out.
    const double c = std::cos(state.theta), s = std::sin(state.theta);
    fopid::WheelTorques tau;
    if (offset_point) {
      // The FOPID on the error of P = c + l (cosθ, sinθ) against P_d, then the exact linearisation.
      const fopid::OffsetPointReference p =
          fopid::offset_point_reference(reference, {speed, 0.0, 0.0}, reference_acceleration, lookahead);
      const std::array<double, 3>& u =
          controller.update({p.x - (state.x + lookahead * c), p.y - (state.y + lookahead * s), 0.0});
      tau = fopid::offset_point_torque(robot, lookahead, p.ddx + u[0], p.ddy + u[1], c, s, state.v, state.omega);
    } else {
      tau = controller.step(error, state, c, s, reference_acceleration);
    }

    if (k % 100 == 0 || k + 1 == samples) {
      std::printf("%8.1f %9.4f %9.4f %10.4f %10.5f %10.5f\n", t, error[0], error[1], error[2], tau.right,
                  tau.left);
    }
    if (t >= 40.0) {
      for (std::size_t i = 0; i < 3; ++i) worst[i] = std::fmax(worst[i], std::abs(error[i]));
    }
    // The torques are held for one sample period while the robot moves.
    plant.advance(state, tau, nullptr, T0 / substeps, substeps);
  }
  const bool tracks = worst[0] < 0.01 && worst[1] < (offset_point ? 0.01 : 0.05) && worst[2] < 0.02;
  std::printf("after 40 s: |e_x| <= %.4f m, |e_y| <= %.4f m, |e_θ| <= %.4f rad: %s\n", worst[0], worst[1],
              worst[2], tracks ? "tracks the line" : "does NOT track the line");
  return tracks ? 0 : 1;
}
