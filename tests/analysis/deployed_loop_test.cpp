// The loop as deployed (docs/model.md §11, open_loop.hpp): the derivative filter in C, the latency
// as z^−L. Checked against the identities of a pure delay, against the deployed controller's own
// impulse response (the FopidController the simulator's bits come from, fed a unit impulse), and
// against the idealised loop run in the time domain.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

#include "analysis/loop_test_support.hpp"
#include "fopid/analysis/loop_margins.hpp"
#include "fopid/analysis/stability.hpp"
#include "fopid/control/controller.hpp"
#include "fopid/tuning/paper_problem.hpp"

namespace fopid {
namespace {

using std::numbers::pi;
constexpr double kT0 = 0.1;
constexpr double kDegrees = 180.0 / pi;

const Gains kGains[] = {paper_optimal_gains(), Gains{4, 0.5, 4, 0.9, 0.8}, Gains{11.0787, 0.550884, 6.10191, 0.0214186, 0.974381}};

LoopElements latency_of(int samples) {
  LoopElements loop;
  loop.latency_samples = samples;
  return loop;
}

TEST(DeployedLoop, ALatencyTurnsThePhaseByLOmegaT0AndLeavesTheMagnitude) {
  for (const Gains& g : kGains) {
    const OpenLoop plain(g, LoopDomain::discrete, kT0);
    for (const int L : {1, 2, 5}) {
      const OpenLoop delayed(g, LoopDomain::discrete, kT0, latency_of(L));
      for (const double w : {0.01, 0.5, 3.0, 15.0, 31.0}) {
        const std::complex<double> expected = plain.at_frequency(w) * std::polar(1.0, -L * w * kT0);
        EXPECT_NEAR(std::abs(delayed.at_frequency(w) - expected), 0.0, 1e-12 * std::abs(expected)) << w;
        EXPECT_NEAR(delayed.plant_phase_rad(w), plain.plant_phase_rad(w) - L * w * kT0, 1e-12);
      }
      // The crossover stays; the phase margin loses L ωc T0.
      const LoopMargins a = loop_margins(plain), b = loop_margins(delayed);
      ASSERT_TRUE(a.crossover_rad_s && b.crossover_rad_s && a.phase_margin_deg && b.phase_margin_deg);
      EXPECT_NEAR(*b.crossover_rad_s, *a.crossover_rad_s, 1e-10 * *a.crossover_rad_s);
      double lost = *a.phase_margin_deg - *b.phase_margin_deg;
      lost -= 360.0 * std::round((lost - L * *a.crossover_rad_s * kT0 * kDegrees) / 360.0);
      EXPECT_NEAR(lost, L * *a.crossover_rad_s * kT0 * kDegrees, 1e-7) << to_string(g) << " L " << L;
    }
  }
  // The continuous loop has no latency (it is the loop without its sampling).
  const OpenLoop c(paper_optimal_gains(), LoopDomain::continuous, kT0, latency_of(3));
  EXPECT_EQ(c.at_frequency(2.0), OpenLoop(paper_optimal_gains(), LoopDomain::continuous, kT0).at_frequency(2.0));
}

// The deployed controller's impulse response: u of channel x for e = δ_k0, with its filter, then
// delayed by L samples (the torques, hence the commanded acceleration, arrive L samples later).
std::vector<double> deployed_impulse_response(const Gains& g, const LoopElements& loop, std::size_t samples) {
  LoopElements outer = loop;
  outer.latency_samples = 0;  // update() gives u; the latency is the torques'
  FractionalSettings fft;     // the full-memory sum by FFT: long responses in O(N log² N)
  fft.method = FractionalMethod::gl_fft;
  FopidController controller(Robot{}, g, kT0, fft, samples, outer);
  std::vector<double> response(static_cast<std::size_t>(loop.latency_samples), 0.0);
  for (std::size_t k = 0; response.size() < samples; ++k) {
    response.push_back(controller.update({k == 0 ? 1.0 : 0.0, 0.0, 0.0})[0]);
  }
  return response;
}

TEST(DeployedLoop, TheAnalysedLoopIsTheDeployedControllersOwnFrequencyResponse) {
  // L(z) of the analysis against Σ h_j z^−j · G(z) from the impulse response h the controller
  // computes sample by sample (filter and latency included), summed at |z| = 1 + ε and
  // extrapolated to the unit circle (loop_test_support.hpp).
  // As loop_margins_test's check of the kernel: near the crossover and above, where the
  // offset ε of the summation circle is small beside |z − 1|.
  const double epsilon = 1e-3;
  const std::size_t samples = 45000;
  for (const Gains& g : kGains) {
    for (const double tau_f : {0.0, 0.05, 0.4}) {
      for (const int L : {0, 1, 3}) {
        LoopElements loop;
        loop.derivative_filter_s = tau_f;
        loop.latency_samples = L;
        const OpenLoop analysed(g, LoopDomain::discrete, kT0, loop);
        const std::vector<double> h = deployed_impulse_response(g, loop, samples);
        for (const double w : {3.0, 8.0, 20.0, 30.0}) {
          const std::complex<double> expected = loop_test::kernel_loop_response(h, kT0, w, epsilon);
          const std::complex<double> got = analysed.at_frequency(w);
          EXPECT_NEAR(std::abs(got - expected), 0.0, 2e-4 * std::abs(expected))
              << to_string(g) << " tau_f " << tau_f << " L " << L << " at " << w;
        }
      }
    }
  }
}

TEST(DeployedLoop, TheFilterIsItsClosedFormInBothDomains) {
  for (const double tau_f : {0.02, 0.3}) {
    LoopElements loop;
    loop.derivative_filter_s = tau_f;
    const Gains g{0, 0, 2.5, 1, 0.7};  // the derivative term alone
    const double p = tau_f / (tau_f + kT0);
    for (const double w : {0.1, 1.0, 10.0, 30.0}) {
      const std::complex<double> z = std::polar(1.0, w * kT0);
      const std::complex<double> F = (1 - p) / (1.0 - p / z);
      const std::complex<double> discrete_plain = OpenLoop(g, LoopDomain::discrete, kT0).controller_at_frequency(w);
      EXPECT_NEAR(std::abs(OpenLoop(g, LoopDomain::discrete, kT0, loop).controller_at_frequency(w) - F * discrete_plain),
                  0.0, 1e-12 * std::abs(discrete_plain));
      const std::complex<double> continuous_plain =
          OpenLoop(g, LoopDomain::continuous, kT0).controller_at_frequency(w);
      const std::complex<double> Fs = 1.0 / std::complex<double>(1.0, w * tau_f);
      EXPECT_NEAR(std::abs(OpenLoop(g, LoopDomain::continuous, kT0, loop).controller_at_frequency(w) -
                           Fs * continuous_plain),
                  0.0, 1e-12 * std::abs(continuous_plain));
    }
  }
}

TEST(DeployedLoop, PhaseSlopeIncludesTheFilterAndTheLatency) {
  LoopElements loop;
  loop.derivative_filter_s = 0.2;
  loop.latency_samples = 2;
  for (const LoopDomain domain : {LoopDomain::continuous, LoopDomain::discrete}) {
    for (const Gains& g : kGains) {
      const OpenLoop open(g, domain, kT0, loop);
      for (const double w : {0.01, 0.3, 3.0, 20.0}) {
        const double h = 1e-5;
        const auto pts = frequency_response(open, w * std::exp(-h), w * std::exp(h), 2);
        const double dphase = (pts[1].phase_deg - pts[0].phase_deg) / (2 * h) / kDegrees;
        const double dmag = (std::log(pts[1].magnitude) - std::log(pts[0].magnitude)) / (2 * h);
        const std::complex<double> slope = open.log_slope(w);
        EXPECT_NEAR(slope.imag(), dphase, 1e-6 * (1 + std::fabs(dphase))) << to_string(g) << " at " << w;
        EXPECT_NEAR(slope.real(), dmag, 1e-6 * (1 + std::fabs(dmag))) << to_string(g) << " at " << w;
      }
    }
  }
}

// The idealised discrete loop of docs/model.md §10 in the time domain with the deployed
// controller: the double integrator under the hold, u from FopidController (filter), delayed by
// L samples. The largest |position| of the last quarter over that of the second.
double deployed_envelope_growth(const Gains& g, const LoopElements& loop, std::size_t samples) {
  LoopElements outer = loop;
  outer.latency_samples = 0;
  FopidController controller(Robot{}, g, kT0, FractionalSettings{}, samples, outer);
  std::vector<double> in_flight(static_cast<std::size_t>(loop.latency_samples), 0.0);
  double position = 1.0, velocity = 0.0, second = 0.0, last = 0.0;
  for (std::size_t k = 0; k < samples; ++k) {
    double u = controller.update({-position, 0.0, 0.0})[0];
    if (!in_flight.empty()) {
      const std::size_t slot = k % in_flight.size();
      std::swap(u, in_flight[slot]);  // u is now the command of L samples ago (0 at first)
    }
    position += kT0 * velocity + 0.5 * kT0 * kT0 * u;
    velocity += kT0 * u;
    if (4 * k >= samples && 4 * k < 2 * samples) second = std::max(second, std::fabs(position));
    if (4 * k >= 3 * samples) last = std::max(last, std::fabs(position));
  }
  return last / second;
}

TEST(DeployedLoop, TheNyquistVerdictWithLatencyAndFilterIsTheTimeDomainsOne) {
  // The offset point's untuned gains: stable as deployed without latency, with a margin that
  // a few samples of latency use up.
  const Gains g{4, 0.5, 4, 0.9, 0.8};
  int stable = 0, unstable = 0;
  for (const int L : {0, 1, 2, 4, 8}) {
    for (const double tau_f : {0.0, 0.3}) {
      LoopElements loop;
      loop.latency_samples = L;
      loop.derivative_filter_s = tau_f;
      const LoopMargins m = loop_margins(OpenLoop(g, LoopDomain::discrete, kT0, loop));
      ASSERT_FALSE(m.nyquist.marginal) << L;
      const double growth = deployed_envelope_growth(g, loop, 6000);
      EXPECT_EQ(m.nyquist.stable, growth < 1.0) << "L " << L << " tau_f " << tau_f << " growth " << growth;
      (m.nyquist.stable ? stable : unstable)++;
    }
  }
  EXPECT_GT(stable, 0);
  EXPECT_GT(unstable, 0);
}

TEST(DeployedLoop, TheStabilityMarginsOfARunAreThoseOfItsLoopElements) {
  LoopElements loop;
  loop.latency_samples = 1;
  const MarginPair deployed = stability_margins(paper_optimal_gains(), kT0, loop);
  const MarginPair ideal = stability_margins(paper_optimal_gains(), kT0, {});
  EXPECT_EQ(deployed.continuous.phase_margin_deg, ideal.continuous.phase_margin_deg);
  EXPECT_LT(*deployed.discrete.phase_margin_deg, *ideal.discrete.phase_margin_deg);
}

}  // namespace
}  // namespace fopid
