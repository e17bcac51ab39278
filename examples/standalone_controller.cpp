// The library's controller on its own: one sample in, wheel torques out, as a robot's control
// loop would call it. Here fopid::Plant stands in for the real robot; on hardware the state
// would come from odometry and the torques would go to the motor drivers.
//
//   standalone_controller [GAINS.json]
//   standalone_controller --offset-point
//       GAINS.json: a result file of fopid_tune tune, a gains file of fopid_tune export (or tune
//       --export), or a metrics file of simulate: the gains with the controller they were tuned
//       with, whole (docs/export.md): the law and its look-ahead, the fractional operator, the
//       derivative filter, the latency, the torque-rate limit, the robot, its torque limit and
//       T0. Default: the paper's gains, with the paper's law and the default settings.
//       --offset-point (without a file): untuned gains (4, 0.5, 4, 0.9, 0.8) under the
//       offset-point law (docs/model.md §9, look-ahead 0.2 m).
//
// The robot starts 10 cm beside a straight reference line, turned by 0.3 rad and at rest; the
// reference moves along x at 0.1 m/s for 60 s. It tracks the line if after 40 s it keeps pace with
// the reference (|e_x| < 1 cm), has its heading (|e_θ| < 0.02 rad) and has removed at least half
// of its lateral offset (|e_y| < 5 cm; under the offset point, which steers towards the path, below
// 1 cm). (With the paper's law the θ channel steers to the path's tangent, not towards the path,
// so on a straight line what is left of the lateral offset after the transient is not corrected
// further, and it grows slowly, erratum E8: see docs/stability.md.)
//
// Exit status: 0 if it tracks the line; 1 if it does not (it says so: "does NOT track the line");
// 2 for a bad command line or gains file.
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include <fopid/control/controller.hpp>
#include <fopid/model/plant.hpp>
#include <fopid/model/robot.hpp>
#include <fopid/outputs/recorded_controller.hpp>
#include <fopid/support/angles.hpp>
#include <fopid/support/errors.hpp>
#include <fopid/tuning/paper_problem.hpp>

int main(int argc, char** argv) {
  const bool offset_point = argc > 1 && std::strcmp(argv[1], "--offset-point") == 0;
  fopid::Gains gains = offset_point ? fopid::Gains{4, 0.5, 4, 0.9, 0.8} : fopid::paper_optimal_gains();
  fopid::SimOptions settings;  // the law, the operator and the loop elements
  if (offset_point) settings.controller.structure = fopid::ControlStructure::offset_point;
  fopid::Robot robot;  // the paper's robot (m = 0.65 kg, r = 3.3 cm, ...)
  double T0 = 0.1;     // s, the controller's sample period
  try {
    if (argc > 2) {
      throw fopid::InputError("usage: standalone_controller [GAINS.json] | standalone_controller --offset-point");
    }
    if (argc == 2 && !offset_point) {
      const fopid::RecordedController recorded = fopid::read_recorded_controller(argv[1], argv[1]);
      gains = recorded.gains;
      if (recorded.spec) {
        settings = recorded.spec->options;
        if (recorded.spec->robot) robot = *recorded.spec->robot;
        if (recorded.spec->sample_time_s) T0 = *recorded.spec->sample_time_s;
      }
    }
  } catch (const fopid::InputError& e) {
    std::fprintf(stderr, "standalone_controller: %s\n", e.what());
    return 2;
  }
  const int substeps = 10;                                        // RK4 steps of the stand-in robot
  const auto samples = static_cast<std::size_t>(std::lround(60.0 / T0));  // 60 s
  const double speed = 0.1;                                       // m/s along the reference line y = 0

  // The whole controller, as tuned: every history and ring is allocated here, once.
  fopid::FopidController controller(robot, gains, T0, settings.fractional, samples, settings.loop, settings.controller);
  const fopid::Plant plant(robot);
  fopid::RobotState state{0.0, 0.1, 0.3, 0.0, 0.0};  // x, y (m), θ (rad), v (m/s), ω (rad/s)

  std::array<double, 3> worst{};  // largest |e_x|, |e_y|, |e_θ| after 40 s
  std::printf("   t (s)   e_x (m)   e_y (m)  e_θ (rad)   τR (N m)   τL (N m)\n");
  for (std::size_t k = 0; k < samples; ++k) {
    const double t = static_cast<double>(k) * T0;
    // The reference at this sample: pose q_d, velocity q_d' and acceleration q_d''.
    const fopid::ReferencePoint reference{{speed * t, 0.0, 0.0}, {speed, 0.0, 0.0}, {0.0, 0.0, 0.0}};
    const std::array<double, 3> error = {reference.q[0] - state.x, reference.q[1] - state.y,
                                         fopid::wrap_angle(reference.q[2] - state.theta)};

    // One sample in, torques out: the law, its clip, the filter, the latency and the rate limit.
    const fopid::WheelTorques tau = controller.control(reference, state);

    if (k % 100 == 0 || k + 1 == samples) {
      std::printf("%8.1f %9.4f %9.4f %10.4f %10.5f %10.5f\n", t, error[0], error[1], error[2], tau.right, tau.left);
    }
    if (t >= 40.0) {
      for (std::size_t i = 0; i < 3; ++i) worst[i] = std::fmax(worst[i], std::abs(error[i]));
    }
    // The torques are held for one sample period while the robot moves.
    plant.advance(state, tau, nullptr, T0 / substeps, substeps);
  }
  const bool offset_law = settings.controller.structure == fopid::ControlStructure::offset_point;
  const bool tracks = worst[0] < 0.01 && worst[1] < (offset_law ? 0.01 : 0.05) && worst[2] < 0.02;
  std::printf("after 40 s: |e_x| <= %.4f m, |e_y| <= %.4f m, |e_θ| <= %.4f rad: %s\n", worst[0], worst[1], worst[2],
              tracks ? "tracks the line" : "does NOT track the line");
  return tracks ? 0 : 1;
}
