// The plant controllers: frequency responses against their formulas, the integer PID and PI
// identities, the discrete kernels against the symbol they expand, and the gains' rules.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <string>
#include <vector>

#include "fopid/control/convolution_quadrature.hpp"
#include "fopid/control/siso_controller.hpp"
#include "fopid/support/errors.hpp"

namespace fopid {
namespace {

using Complex = std::complex<double>;

SisoController parallel(ParameterVector g, std::optional<double> filter = std::nullopt) {
  return {{SisoControllerForm::fopid, filter}, g};
}
SisoController series(ParameterVector g) { return {{SisoControllerForm::fopid_series, std::nullopt}, g}; }

TEST(SisoController, WholeOrdersAreTheIntegerPidAndItsSeriesForm) {
  const Complex s(0.0, 0.7);
  const Complex pid = parallel({2.72, 0.985, 1.72, 1, 1}).frequency_response(0.7);
  EXPECT_NEAR(std::abs(pid - (2.72 + 0.985 / s + 1.72 * s)), 0.0, 1e-14);
  const Complex pidf = parallel({2.72, 0.985, 1.72, 1, 1}, 0.00875).frequency_response(0.7);
  EXPECT_NEAR(std::abs(pidf - (2.72 + 0.985 / s + 1.72 * s / (0.00875 * s + 1.0))), 0.0, 1e-14);
  const Complex lead_lag = series({1.4, 1.0, 0.4, 1, 10}).frequency_response(0.7);
  EXPECT_NEAR(std::abs(lead_lag - 1.4 * (s + 1.0) / s * (0.4 * s + 1.0) / (0.04 * s + 1.0)), 0.0, 1e-14);
  // Td = 0 is the PI Kp (1 + 1/(Ti s)) = Kp + (Kp/Ti)/s.
  EXPECT_NEAR(std::abs(series({1.5, 2.0, 0.0, 1.3, 10}).frequency_response(0.7) -
                       parallel({1.5, 0.75, 0.0, 1, 0.5}).frequency_response(0.7)),
              0.0, 1e-14);
}

TEST(SisoController, FractionalOrdersArePrincipalPowers) {
  const SisoController c = parallel({-0.002934, 0.01030, 0.05335, 0.9, 0.5});
  for (double omega : {0.01, 0.1, 1.0}) {
    const Complex expected = -0.002934 + 0.01030 * std::pow(omega, -0.9) * std::polar(1.0, -0.9 * std::numbers::pi / 2) +
                             0.05335 * std::pow(omega, 0.5) * std::polar(1.0, 0.5 * std::numbers::pi / 2);
    EXPECT_NEAR(std::abs(c.frequency_response(omega) - expected), 0.0, 1e-15 * std::abs(expected) + 1e-17);
    EXPECT_NEAR(std::abs(c.at(Complex(0.0, omega)) - expected), 0.0, 1e-13 * std::abs(expected));
  }
}

TEST(SisoController, LogSlopeIsTheDerivativeOfLnCAlongLnOmega) {
  for (const SisoController& c : {parallel({1.2, 0.9, 0.5, 0.9, 0.6}), parallel({1.2, 0.9, 0.5, 0.9, 1.6}, 0.05),
                                  series({4.693, 1.011, 0.0258, 1.2, 10}), series({0.7, 3.0, 2.0, 0.4, 3})}) {
    for (double omega : {0.05, 1.0, 30.0}) {
      const double d = 1e-5;
      const Complex up = c.frequency_response(omega * std::exp(d)), down = c.frequency_response(omega * std::exp(-d));
      const Complex numeric((std::log(std::abs(up)) - std::log(std::abs(down))) / (2 * d), std::arg(up / down) / (2 * d));
      EXPECT_NEAR(std::abs(c.log_slope(omega) - numeric), 0.0, 1e-7) << omega;
    }
  }
}

// The kernels are the power-series coefficients of A(δ(ζ)/h) and B(δ(ζ)/h): summed at ζ inside the
// unit disk they give C at s = δ(ζ)/h.
TEST(SisoController, TheDiscreteKernelsExpandTheControllerAtTheBdf2Symbol) {
  const double h = 0.01;
  const std::size_t n = 3000;  // 0.9^3000: the truncation is far below rounding
  for (const SisoController& c : {parallel({1.2, 0.9, 0.5, 0.9, 0.6}), parallel({2.72, 0.985, 1.72, 1, 1}, 0.00875),
                                  series({4.693, 1.011, 0.0258, 1.2, 10}), series({1.4, 1.0, 0.4, 1, 10})}) {
    const DiscreteSisoKernels k = discrete_siso_kernels(c, h, n);
    for (double theta : {0.0, 0.3, 2.0}) {
      const Complex zeta = std::polar(0.9, -theta);
      Complex a = 0.0, b = 0.0, power = 1.0;
      for (std::size_t j = 0; j < n; ++j, power *= zeta) {
        a += k.error[j] * power;
        if (j < k.output.size()) b += k.output[j] * power;
      }
      const Complex s = (1.5 - 2.0 * zeta + 0.5 * zeta * zeta) / h;
      EXPECT_NEAR(std::abs(a / b - c.at(s)), 0.0, 1e-10 * std::abs(c.at(s))) << theta;
    }
  }
}

TEST(SisoController, KernelLengthsDependOnTheFormAlone) {
  // b = 1 exactly and b = 1.0000001 give kernels of one length: lanes of a batch line up.
  EXPECT_EQ(discrete_siso_kernels(parallel({1, 1, 1, 1, 1}), 0.1, 50).error.size(), 50u);
  EXPECT_EQ(discrete_siso_kernels(parallel({1, 1, 1, 1, 1.0000001}), 0.1, 50).error.size(), 50u);
  EXPECT_EQ(discrete_siso_kernels(parallel({1, 1, 1, 1, 1}), 0.1, 50).output, (std::vector<double>{1.0}));
  EXPECT_EQ(discrete_siso_kernels(parallel({1, 1, 1, 1, 1}, 0.2), 0.1, 50).output, (std::vector<double>{4.0, -4.0, 1.0}));
  EXPECT_EQ(discrete_siso_kernels(series({1, 1, 1, 1, 10}), 0.1, 50).output.size(), 50u);
  // The integer PID's kernel: Kp δ + Ki h (1 − 3^−(j+1)) + Kd (3/2, −2, 1/2)/h.
  const DiscreteSisoKernels pid = discrete_siso_kernels(parallel({2, 0.5, 0.25, 1, 1}), 0.125, 10);
  for (std::size_t j = 0; j < 10; ++j) {
    const double stencil = j == 0 ? 1.5 : j == 1 ? -2.0 : j == 2 ? 0.5 : 0.0;
    const double expected = (j == 0 ? 2.0 : 0.0) + 0.5 * 0.125 * (1.0 - std::pow(3.0, -static_cast<double>(j + 1))) +
                            0.25 * stencil / 0.125;
    EXPECT_NEAR(pid.error[j], expected, 1e-15) << j;
  }
}

TEST(SisoController, TheDiscreteFrequencyResponseTendsToTheContinuousOneAtSecondOrder) {
  const SisoController c = series({4.693, 1.011, 0.0258, 1.2, 10});
  const double omega = 2.0;
  const double e1 = std::abs(c.discrete_frequency_response(omega, 0.01) / c.frequency_response(omega) - 1.0);
  const double e2 = std::abs(c.discrete_frequency_response(omega, 0.005) / c.frequency_response(omega) - 1.0);
  EXPECT_NEAR(std::log2(e1 / e2), 2.0, 0.05);
}

TEST(SisoController, TheDiscreteControllerRunsItsRecursion) {
  const SisoController c = series({1.4, 1.0, 0.4, 1.1, 10});
  const double h = 0.05;
  const std::size_t n = 200;
  const DiscreteSisoKernels k = discrete_siso_kernels(c, h, n);
  DiscreteSisoController controller(c, h, n);
  std::vector<double> e(n), u(n);
  for (std::size_t i = 0; i < n; ++i) {
    e[i] = std::sin(0.1 * static_cast<double>(i)) + 0.5;
    u[i] = controller.step(e[i]);
    double direct = 0.0;
    for (std::size_t j = 0; j <= i; ++j) direct += k.error[j] * e[i - j];
    for (std::size_t j = 1; j <= i; ++j) direct -= k.output[j] * u[i - j];
    EXPECT_NEAR(u[i], direct / k.output[0], 1e-12 * (1 + std::fabs(u[i]))) << i;
  }
  EXPECT_THROW(controller.step(0.0), std::logic_error);
  controller.reset();
  EXPECT_EQ(controller.step(e[0]), u[0]);
}

TEST(SisoController, GainsFollowTheirFormsRules) {
  EXPECT_NO_THROW(parallel({-0.002934, 0.01030, 0.05335, 0.9, 0.5}).validate("g"));  // negative gains are fine
  EXPECT_NO_THROW(parallel({1, 1, 1, 2, 2}).validate("g"));
  const std::vector<std::pair<SisoController, std::string>> cases = {
      {parallel({1, 1, 1, 0, 1}), "g a = 0: must be in (0, 2]"},
      {parallel({1, 1, 1, 1, 2.5}), "g b = 2.5: must be in (0, 2]"},
      {parallel({NAN, 1, 1, 1, 1}), "g Kp = nan: must be a finite number"},
      {parallel({1, 1, 1, 1, 1}, 0.0), "g: derivative_filter_s = 0: must be > 0"},
      {series({1, 0, 1, 1, 10}), "g Ti = 0: must be > 0"},
      {series({1, 1, -1, 1, 10}), "g Td = -1: must be >= 0"},
      {series({1, 1, 1, 0, 10}), "g nu = 0: must be in (0, 2]"},
      {series({1, 1, 1, 1, 0}), "g N = 0: must be > 0"},
      {{{SisoControllerForm::fopid_series, 0.1}, {1, 1, 1, 1, 10}},
       "g: derivative_filter_s = 0.1: only for the fopid form (fopid_series filters its derivative with N)"},
  };
  for (const auto& [c, message] : cases) {
    try {
      c.validate("g");
      ADD_FAILURE() << message;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), message);
    }
  }
}

TEST(SisoController, GainsAsText) {
  const SisoControllerSpec fopid{SisoControllerForm::fopid, std::nullopt};
  const SisoControllerSpec fopid_series{SisoControllerForm::fopid_series, std::nullopt};
  EXPECT_EQ(parse_siso_controller("Kp=1.14,Ki=0.454,Kd=0,a=1,b=1", fopid, "--gains").gains,
            (ParameterVector{1.14, 0.454, 0, 1, 1}));
  EXPECT_EQ(parse_siso_controller(" b=1, a=1 ,Kd=0,Ki=0.454,Kp=-1.14", fopid, "--gains").gains,
            (ParameterVector{-1.14, 0.454, 0, 1, 1}));
  EXPECT_EQ(parse_siso_controller("4.693,1.011,0.0258,1.2,10", fopid_series, "--gains").gains,
            (ParameterVector{4.693, 1.011, 0.0258, 1.2, 10}));
  const std::vector<std::tuple<std::string, SisoControllerSpec, std::string>> cases = {
      {"Kp=1,Ti=2,Td=0,nu=1,N=10", fopid, "--gains: Ti is a gain of fopid_series, not of fopid (expected Kp, Ki, Kd, a, b)"},
      {"Kp=1,Ki=2,Kd=0,a=1,b=1", fopid_series,
       "--gains: Ki is a gain of fopid, not of fopid_series (expected Kp, Ti, Td, nu, N)"},
      {"Kp=1,Kx=2", fopid, "--gains: unknown gain \"Kx\" (expected Kp, Ki, Kd, a, b)"},
      {"Kp=1,Ki=2,Kd=0,a=1", fopid, "--gains = \"Kp=1,Ki=2,Kd=0,a=1\": b is missing (give all of Kp, Ki, Kd, a, b)"},
      {"Kp=1,Kp=2", fopid, "--gains: Kp is given twice"},
      {"Kp=x,Ki=2,Kd=0,a=1,b=1", fopid, "--gains Kp = \"x\": must be a number"},
      {"1,2,3", fopid, "--gains = \"1,2,3\": expected Kp, Ki, Kd, a, b as NAME=VALUE or five values in that order, got 3 item(s)"},
      {"1,0,1,1,10", fopid_series, "--gains Ti = 0: must be > 0"},
  };
  for (const auto& [text, spec, message] : cases) {
    try {
      parse_siso_controller(text, spec, "--gains");
      ADD_FAILURE() << text;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), message) << text;
    }
  }
}

TEST(SisoController, NamesAndOrigin) {
  EXPECT_EQ(siso_controller_form_from_string("fopid_series", "--controller"), SisoControllerForm::fopid_series);
  EXPECT_THROW(siso_controller_form_from_string("pid", "--controller"), InputError);
  EXPECT_EQ(siso_parameter_names(SisoControllerForm::fopid_series)[3], "nu");
  EXPECT_EQ(parallel({1, 1, 1, 0.7, 1}).origin_pole_order(), 0.7);
  EXPECT_EQ(parallel({1, 0, 1, 0.7, 1}).origin_pole_order(), 0.0);
  EXPECT_EQ(parallel({0, 0, 1, 0.7, 0.4}).origin_pole_order(), -0.4);
  EXPECT_EQ(series({1, 1, 1, 1, 10}).origin_pole_order(), 1.0);
}

}  // namespace
}  // namespace fopid
