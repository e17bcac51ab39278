// The exported controller (export.hpp): the C header holds the library's GL weights and kernels and
// Oustaloup's sections, compiles as strict C99 and computes the torques of FopidController; the
// closed loop of every operator and law is in tests/outputs/controller_export_test.cpp.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <vector>

#include "fopid/control/control_structure.hpp"
#include "fopid/control/controller.hpp"
#include "fopid/control/export.hpp"
#include "fopid/control/fractional.hpp"
#include "fopid/control/gains.hpp"
#include "fopid/support/angles.hpp"
#include "fopid/support/errors.hpp"
#include "support/test_support.hpp"

namespace fopid {
namespace {

using ::testing::HasSubstr;
using testing_support::read_file;
using testing_support::run_cli;
using testing_support::TempDir;

const Gains kGains{12.5, 0.75, 6.25, 0.35, 0.6};

// The numbers of the C array `name` (of size `size`) in a header.
std::vector<double> c_array(const std::string& header, const std::string& name,
                            const std::string& size = "FOPID_MEMORY_LENGTH") {
  const std::string start = "static const fopid_real " + name + "[" + size + "] = {";
  const std::size_t begin = header.find(start);
  if (begin == std::string::npos) return {};
  const std::size_t end = header.find("};", begin);
  std::string body = header.substr(begin + start.size(), end - begin - start.size());
  for (char& c : body) c = c == ',' ? ' ' : c;
  std::istringstream in(body);
  std::vector<double> values;
  std::string token;
  while (in >> token) values.push_back(std::strtod(token.c_str(), nullptr));
  return values;
}

// The gl_short controller of memory M (the form every header had before the export kept the
// operator as tuned).
ControllerImplementation make_export(std::size_t memory, std::optional<double> tau_max = std::nullopt,
                                     const ControllerSettings& law = {}) {
  Robot robot;
  robot.tau_max_N_m = tau_max;
  FractionalSettings fractional;
  fractional.method = FractionalMethod::gl_short;
  fractional.memory_length = static_cast<int>(memory);
  return implement_controller(kGains, robot, 0.1, law, fractional, {}, 600, Precision::double_precision,
                              "a test */ that tries to close the comment");
}

TEST(Export, HeaderHoldsTheLibrarysWeightsAndTheFusedKernel) {
  const std::string h = controller_c_header(make_export(64));
  EXPECT_EQ(c_array(h, "fopid_integral_weights"), grunwald_letnikov_weights(-kGains.a, 64));
  EXPECT_EQ(c_array(h, "fopid_derivative_weights"), grunwald_letnikov_weights(kGains.b, 64));
  const std::vector<double> kernel = c_array(h, "fopid_kernel");
  EXPECT_EQ(kernel, fused_gl_kernel(kGains, 0.1, 64));
  ASSERT_EQ(kernel.size(), 64u);
  // c_j = Kp δ_j0 + Ki T0^a w_j(−a) + Kd T0^−b w_j(b)
  const auto wi = grunwald_letnikov_weights(-kGains.a, 64);
  const auto wd = grunwald_letnikov_weights(kGains.b, 64);
  for (std::size_t j = 0; j < 64; ++j) {
    const double expected = (j == 0 ? kGains.Kp : 0.0) + kGains.Ki * std::pow(0.1, kGains.a) * wi[j] +
                            kGains.Kd * std::pow(0.1, -kGains.b) * wd[j];
    EXPECT_NEAR(kernel[j], expected, 1e-12 * std::max(1.0, std::abs(expected))) << j;
  }
  EXPECT_THAT(h, HasSubstr("#define FOPID_MEMORY_LENGTH 64"));
  EXPECT_THAT(h, HasSubstr("#define FOPID_KP 12.5"));
  EXPECT_THAT(h, HasSubstr("#define FOPID_A 0.35"));
  EXPECT_THAT(h, HasSubstr("#define FOPID_T0_S 0.1"));
  EXPECT_THAT(h, HasSubstr("#define FOPID_HAS_TAU_MAX 0"));
  // The note is a // comment, verbatim: its "*/" cannot end a comment there.
  EXPECT_THAT(h, HasSubstr("\n// Tuned with: a test */ that tries to close the comment\n"));
}

TEST(Export, BadExportsAreInputErrors) {
  const auto implement = [](std::size_t memory, Gains gains, double T0) {
    return implement_controller(gains, Robot{}, T0, {}, {}, {}, memory, Precision::double_precision);
  };
  EXPECT_THAT([&] { implement(0, kGains, 0.1); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("ControllerExport::memory = 0: must be in [1, 1000000]")));
  EXPECT_EQ(implement(kMaxExportMemory, kGains, 0.1).window, kMaxExportMemory);
  Gains bad = kGains;
  bad.Kd = std::nan("");
  EXPECT_THAT([&] { implement(10, bad, 0.1); }, ::testing::ThrowsMessage<InputError>(HasSubstr("Kd")));
  EXPECT_THAT([&] { implement(10, kGains, 0.0); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("ControllerExport::sample_time_s = 0")));
  EXPECT_THAT([] { precision_from_string("half", "--precision"); },
              ::testing::ThrowsMessage<InputError>(
                  HasSubstr("--precision = \"half\": unknown precision (expected one of: double, float)")));
}

TEST(Export, EachOperatorKeepsWhatItWasTunedWith) {
  const auto with = [](FractionalMethod method) {
    FractionalSettings f;
    f.method = method;
    f.memory_length = 100;
    f.block_length = 25;
    return implement_controller(kGains, Robot{}, 0.1, {}, f, {}, 1130, Precision::double_precision);
  };
  // Full GL (and gl_fft, the same sum): the kernel over the longest run, the fused one.
  for (const FractionalMethod m : {FractionalMethod::gl, FractionalMethod::gl_fft}) {
    const ControllerImplementation im = with(m);
    EXPECT_EQ(im.window, 1130u);
    EXPECT_EQ(im.history_length, 1130u);
    EXPECT_EQ(im.kernel, fused_gl_kernel(kGains, 0.1, 1130));
  }
  EXPECT_EQ(with(FractionalMethod::gl_short).kernel, fused_gl_kernel(kGains, 0.1, 100));
  // gl_blocked: the exact window, then whole blocks up to the longest run, each the mean kernel
  // of its lags (BlockedTail's), and the lag that leaves the last block in the history.
  const ControllerImplementation blocked = with(FractionalMethod::gl_blocked);
  EXPECT_EQ(blocked.window, 100u);
  EXPECT_EQ(blocked.block_count(), 42u);  // ⌈(1130 − 100) / 25⌉
  EXPECT_EQ(blocked.history_length, 100u + 42u * 25u + 1u);
  const std::vector<double> full = fused_gl_kernel(kGains, 0.1, 100 + 42 * 25);
  double mean = 0;
  for (std::size_t j = 100 + 41 * 25; j < 100 + 42 * 25; ++j) mean += full[j];
  EXPECT_NEAR(blocked.block_weights.back(), mean / 25, 1e-15 * std::abs(mean));
  // With a derivative filter, the kernel's two parts.
  LoopElements loop;
  loop.derivative_filter_s = 0.2;
  const ControllerImplementation split = implement_controller(kGains, Robot{}, 0.1, {}, {}, loop, 300,
                                                               Precision::double_precision);
  const SplitKernel parts = split_gl_kernel(kGains, 0.1, 300);
  EXPECT_EQ(split.kernel, parts.proportional_integral);
  EXPECT_EQ(split.derivative_kernel, parts.derivative);
  EXPECT_EQ(split.filter.pole, 0.2 / (0.2 + 0.1));
}

TEST(Export, OustaloupsSectionsInPairsAreItsCascade) {
  // The second-order sections, run on a signal, give the first-order cascade of
  // FractionalOperator to rounding: the same filter, multiplied out.
  FractionalSettings f;
  f.method = FractionalMethod::oustaloup;
  f.oustaloup_order = 5;  // 11 sections: five pairs and one alone
  f.band_high_rad_s = 20;
  for (const double alpha : {-0.7, 0.45}) {
    const std::vector<Biquad> sections = oustaloup_biquads(alpha, f, 0.1);
    ASSERT_EQ(sections.size(), 6u);
    EXPECT_EQ(sections.back().b2, 0.0);
    EXPECT_EQ(sections.back().a2, 0.0);
    const double gain = OustaloupFilter::design(alpha, 5, f.band_low_rad_s, f.band_high_rad_s).gain;
    FractionalOperator reference(alpha, 0.1, f, 500);
    std::vector<std::array<double, 4>> state(sections.size(), {0, 0, 0, 0});
    for (int k = 0; k < 500; ++k) {
      double x = std::sin(0.05 * k) + (k == 0 ? 1.0 : 0.0);
      const double expected = reference.step(x);
      for (std::size_t i = 0; i < sections.size(); ++i) {
        const Biquad& s = sections[i];
        auto& z = state[i];
        const double y = s.b0 * x + s.b1 * z[0] + s.b2 * z[1] - s.a1 * z[2] - s.a2 * z[3];
        z = {x, z[0], y, z[2]};
        x = y;
      }
      EXPECT_NEAR(gain * x, expected, 1e-10 * (1 + std::abs(expected))) << alpha << " " << k;
    }
  }
}

// A C program that runs the header's controller over a fixed error sequence and prints the
// torques, one sample per line.
const char* kDriver = R"(#include <stdio.h>
#include <math.h>
#include "fopid_controller.h"

int main(void) {
  static fopid_controller c;
  int k;
  fopid_reset(&c);
  for (k = 0; k < 120; ++k) {
    const double t = 0.1 * k;
    double e[3], acc[3], tau_right, tau_left;
    e[0] = 0.1 * cos(0.3 * t);
    e[1] = 0.05 * sin(0.2 * t) - 0.02;
    e[2] = fopid_wrap_angle(3.0 + 0.5 * sin(t));
    acc[0] = 0.01 * cos(t);
    acc[1] = -0.02;
    acc[2] = 0.001 * t;
    fopid_step(&c, e, 0.2 + 0.01 * t, 0.1 * sin(t), acc, &tau_right, &tau_left);
    printf("%.17g %.17g\n", tau_right, tau_left);
  }
  return FOPID_MEMORY_LENGTH > 0 ? 0 : 1;
}
)";

// The same sequence through the library's controller, with the same memory (gl_short).
std::vector<std::pair<double, double>> library_torques(std::size_t memory, std::optional<double> tau_max) {
  Robot robot;
  robot.tau_max_N_m = tau_max;
  FractionalSettings settings;
  settings.method = FractionalMethod::gl_short;
  settings.memory_length = static_cast<int>(memory);
  FopidController controller(robot, kGains, 0.1, settings, 120);
  std::vector<std::pair<double, double>> out;
  for (int k = 0; k < 120; ++k) {
    const double t = 0.1 * k;
    const std::array<double, 3> e = {0.1 * std::cos(0.3 * t), 0.05 * std::sin(0.2 * t) - 0.02,
                                     wrap_angle(3.0 + 0.5 * std::sin(t))};
    RobotState state;
    state.theta = 0.2 + 0.01 * t;
    state.omega = 0.1 * std::sin(t);
    const WheelTorques tau = controller.step(e, state, std::cos(state.theta), std::sin(state.theta),
                                             {0.01 * std::cos(t), -0.02, 0.001 * t});
    out.emplace_back(tau.right, tau.left);
  }
  return out;
}

class ExportCompiles : public ::testing::TestWithParam<std::pair<std::size_t, std::optional<double>>> {};

TEST_P(ExportCompiles, AsStrictC99AndMatchesTheLibrarysController) {
  const std::string compiler = FOPID_C_COMPILER;
  if (compiler.empty()) FOPID_SKIP_FOR_MISSING("a C compiler at configure time (gcc or cc; Debian: gcc)");
  const auto [memory, tau_max] = GetParam();
  TempDir dir;
  testing_support::write_file(dir.file("fopid_controller.h"), controller_c_header(make_export(memory, tau_max)));
  testing_support::write_file(dir.file("driver.c"), kDriver);
  const std::string command = compiler + " -std=c99 -Wall -Wextra -Wpedantic -Wconversion -Werror -O1 -o " +
                              dir.file("driver") + " " + dir.file("driver.c") + " -lm 2>" + dir.file("cc.err") +
                              " && " + dir.file("driver") + " >" + dir.file("out.txt");
  ASSERT_EQ(std::system(command.c_str()), 0) << read_file(dir.file("cc.err"));
  std::istringstream in(read_file(dir.file("out.txt")));
  const auto expected = library_torques(memory, tau_max);
  double right = 0, left = 0;
  std::size_t k = 0;
  bool clipped = false;
  while (in >> right >> left) {
    ASSERT_LT(k, expected.size());
    // The sums run in another order than the library's: equal up to rounding.
    EXPECT_NEAR(right, expected[k].first, 1e-12 * std::max(1.0, std::abs(expected[k].first))) << k;
    EXPECT_NEAR(left, expected[k].second, 1e-12 * std::max(1.0, std::abs(expected[k].second))) << k;
    clipped = clipped || (tau_max && std::abs(right) == *tau_max);
    ++k;
  }
  EXPECT_EQ(k, 120u);
  if (tau_max) {
    EXPECT_TRUE(clipped) << "the limit was never reached: the test does not check clipping";
  }
}

// Memory 30 < 120 samples (the ring buffer wraps), 200 > 120 (full memory), a torque limit.
INSTANTIATE_TEST_SUITE_P(Memories, ExportCompiles,
                         ::testing::Values(std::make_pair(std::size_t{30}, std::optional<double>{}),
                                           std::make_pair(std::size_t{120}, std::optional<double>{}),
                                           std::make_pair(std::size_t{30}, std::optional<double>{0.002})));

// The offset point (FOPID_OFFSET_POINT): a reference on a circle, a pose beside it.
const char* kOffsetPointDriver = R"(#include <stdio.h>
#include <math.h>
#include "fopid_controller.h"

int main(void) {
  static fopid_controller c;
  int k;
  fopid_reset(&c);
  for (k = 0; k < 120; ++k) {
    const double t = 0.1 * k;
    const double q_d[3] = {cos(0.1 * t), sin(0.1 * t), 1.5707963267948966 + 0.1 * t};
    const double dq_d[3] = {-0.1 * sin(0.1 * t), 0.1 * cos(0.1 * t), 0.1};
    const double ddq_d[3] = {-0.01 * cos(0.1 * t), -0.01 * sin(0.1 * t), 0.0};
    double tau_right, tau_left;
    fopid_offset_point_step(&c, q_d, dq_d, ddq_d, q_d[0] + 0.05 * cos(t), q_d[1] - 0.03, q_d[2] + 0.2 * sin(t),
                            0.1 + 0.01 * t, 0.1 * cos(t), &tau_right, &tau_left);
    printf("%.17g %.17g\n", tau_right, tau_left);
  }
  return FOPID_OFFSET_POINT == 1 ? 0 : 1;
}
)";

TEST(Export, OffsetPointHeaderMatchesTheLibrarysLaw) {
  const std::string compiler = FOPID_C_COMPILER;
  if (compiler.empty()) FOPID_SKIP_FOR_MISSING("a C compiler at configure time (gcc or cc; Debian: gcc)");
  const ControllerImplementation e = make_export(50, 0.05, {ControlStructure::offset_point, 0.15});
  TempDir dir;
  testing_support::write_file(dir.file("fopid_controller.h"), controller_c_header(e));
  testing_support::write_file(dir.file("driver.c"), kOffsetPointDriver);
  const std::string command = compiler + " -std=c99 -Wall -Wextra -Wpedantic -Wconversion -Werror -O1 -o " +
                              dir.file("driver") + " " + dir.file("driver.c") + " -lm 2>" + dir.file("cc.err") +
                              " && " + dir.file("driver") + " >" + dir.file("out.txt");
  ASSERT_EQ(std::system(command.c_str()), 0) << read_file(dir.file("cc.err"));
  FractionalSettings settings;
  settings.method = FractionalMethod::gl_short;
  settings.memory_length = 50;
  FopidController controller(e.robot, kGains, 0.1, settings, 120);
  std::istringstream in(read_file(dir.file("out.txt")));
  for (int k = 0; k < 120; ++k) {
    const double t = 0.1 * k;
    const std::array<double, 3> q = {std::cos(0.1 * t), std::sin(0.1 * t), std::numbers::pi / 2 + 0.1 * t};
    const std::array<double, 3> dq = {-0.1 * std::sin(0.1 * t), 0.1 * std::cos(0.1 * t), 0.1};
    const std::array<double, 3> ddq = {-0.01 * std::cos(0.1 * t), -0.01 * std::sin(0.1 * t), 0.0};
    const double x = q[0] + 0.05 * std::cos(t), y = q[1] - 0.03, theta = q[2] + 0.2 * std::sin(t);
    const OffsetPointReference p = offset_point_reference(q, dq, ddq, 0.15);
    const std::array<double, 3>& u =
        controller.update({p.x - (x + 0.15 * std::cos(theta)), p.y - (y + 0.15 * std::sin(theta)), 0.0});
    const WheelTorques tau = offset_point_torque(e.robot, 0.15, p.ddx + u[0], p.ddy + u[1], std::cos(theta),
                                                 std::sin(theta), 0.1 + 0.01 * t, 0.1 * std::cos(t));
    double right = 0, left = 0;
    ASSERT_TRUE(in >> right >> left) << k;
    EXPECT_NEAR(right, tau.right, 1e-12) << k;
    EXPECT_NEAR(left, tau.left, 1e-12) << k;
  }
}

TEST(CliExport, TuneWritesTheGainsAndTheHeader) {
  TempDir dir;
  const auto r = run_cli("--scenario circle --budget 20 --quiet --out " + dir.file("r.json") + " --export " +
                         dir.file("best.json") + " --export-header " + dir.file("c/fopid_controller.h") +
                         " --export-memory 50");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto result = nlohmann::json::parse(read_file(dir.file("r.json")));
  const auto best = nlohmann::json::parse(read_file(dir.file("best.json")));
  // The gains, their controller, and where they come from (outputs/controller_export.hpp).
  EXPECT_EQ(best["schema"], kExportSchema);
  EXPECT_EQ(best["tuned"]["result"], dir.file("r.json"));
  EXPECT_EQ(best["tuned"]["interrupted"], false);
  for (const char* name : {"Kp", "Ki", "Kd", "a", "b"}) EXPECT_EQ(best[name], result["table1"]["optimal"][name]);
  EXPECT_EQ(best["controller_spec"]["settings"]["fractional"], "gl");
  EXPECT_EQ(best["implementation"]["window"], 50);  // --export-memory 50: full GL over 50 samples
  const auto simulated = run_cli("simulate --scenario circle --gains " + dir.file("best.json"));
  EXPECT_EQ(simulated.exit_code, 0) << simulated.err;
  const std::string header = read_file(dir.file("c/fopid_controller.h"));
  EXPECT_THAT(header, HasSubstr("#define FOPID_MEMORY_LENGTH 50"));
  // The command as typed: the program's path, as run_cli runs it.
  EXPECT_THAT(header, HasSubstr("Tuned with: " + std::string(FOPID_TUNE_BINARY) + " --scenario circle"));
  EXPECT_EQ(c_array(header, "fopid_derivative_weights"),
            grunwald_letnikov_weights(best["b"].get<double>(), 50));
}

// A path holding "*/" (and "/*") would end (or nest) a /* */ comment: the header's "Tuned with"
// line is a // comment that holds the recorded command verbatim, and the header compiles.
TEST(CliExport, TheHeaderCommentHoldsACommentEndInAPathVerbatim) {
  const std::string compiler = FOPID_C_COMPILER;
  if (compiler.empty()) FOPID_SKIP_FOR_MISSING("a C compiler at configure time (gcc or cc; Debian: gcc)");
  TempDir dir;
  const std::string header = dir.file("c/*x*/fopid_controller.h");
  const auto r = run_cli("--scenario circle --budget 20 --quiet --out " + dir.file("r.json") + " --export-header " +
                         testing_support::shell_word(header));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string command = nlohmann::json::parse(read_file(dir.file("r.json")))["command"];
  EXPECT_THAT(command, HasSubstr("'" + header + "'"));
  const std::string text = read_file(header);
  EXPECT_THAT(text, HasSubstr("\n// Tuned with: " + command + " (best run ea, cost "));
  testing_support::write_file(dir.file("use.c"), "#include \"fopid_controller.h\"\nint main(void) { return 0; }\n");
  const std::string compile = compiler + " -std=c99 -Wall -Wextra -Wpedantic -Wconversion -Werror -I " +
                              testing_support::shell_word(dir.file("c/*x*")) + " -o " + dir.file("use") + " " +
                              dir.file("use.c") + " -lm 2>" + dir.file("cc.err");
  EXPECT_EQ(std::system(compile.c_str()), 0) << read_file(dir.file("cc.err"));
}

TEST(CliExport, BadExportFlagsFailBeforeTheRun) {
  TempDir dir;
  const auto memory = run_cli("--scenario circle --budget 20 --quiet --out " + dir.file("r.json") +
                              " --export-header " + dir.file("c.h") + " --export-memory 0");
  EXPECT_EQ(memory.exit_code, 2);
  EXPECT_THAT(memory.err, HasSubstr("--export-memory = 0: must be in [1, 1000000]"));
  const auto unwritable = run_cli("--scenario circle --budget 20 --quiet --out " + dir.file("r.json") +
                                  " --export /proc/nope/best.json");
  EXPECT_EQ(unwritable.exit_code, 2);
  EXPECT_THAT(unwritable.err, HasSubstr("--export"));
  EXPECT_FALSE(std::filesystem::exists(dir.file("r.json")));
}

}  // namespace
}  // namespace fopid
