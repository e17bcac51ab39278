#include "fopid/sim/simulate.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "fopid/control/controller.hpp"
#include "fopid/model/plant.hpp"
#include "fopid/support/angles.hpp"
#include "fopid/support/errors.hpp"
#include "support/text.hpp"

namespace fopid {

void SimOptions::validate(double sample_time_s) const {
  fractional.validate(sample_time_s);
  if (!(std::isfinite(error_cap) && error_cap > 0)) {
    throw InputError("SimOptions::error_cap = " + format_double(error_cap) + ": must be > 0");
  }
}

nlohmann::json SimOptions::to_json() const {
  return {{"criterion", std::string(to_string(criterion))},
          {"fractional", std::string(to_string(fractional.method))},
          {"memory_length", fractional.memory_length},
          {"block_length", fractional.block_length},
          {"oustaloup_order", fractional.oustaloup_order},
          {"band_low_rad_s", fractional.band_low_rad_s},
          {"band_high_rad_s", fractional.band_high_rad_s},
          {"error_cap", error_cap}};
}

CompiledScenario::CompiledScenario(Scenario scenario) : scenario_(std::move(scenario)) {
  const std::size_t n = scenario_.sample_count();
  const double T0 = scenario_.sample_time_s;
  references_ = sample_reference(scenario_.reference, T0, n);
  if (scenario_.disturbance.active) {
    const std::size_t times = 2 * static_cast<std::size_t>(scenario_.substeps) + 1;
    const double half_step = 0.5 * T0 / scenario_.substeps;
    disturbances_.resize(2 * times * n);
    for (std::size_t k = 0; k < n; ++k) {
      for (std::size_t i = 0; i < times; ++i) {
        const auto d = scenario_.disturbance.at(static_cast<double>(k) * T0 +
                                                static_cast<double>(i) * half_step);
        disturbances_[2 * (k * times + i)] = d[0];
        disturbances_[2 * (k * times + i) + 1] = d[1];
      }
    }
  }
}

const double* CompiledScenario::disturbance_at_sample(std::size_t k) const {
  if (disturbances_.empty()) return nullptr;
  return disturbances_.data() + 2 * k * (2 * static_cast<std::size_t>(scenario_.substeps) + 1);
}

namespace {

// The outer loops of W candidates. With the GL methods the fused kernels and the error
// histories are interleaved by lane (index i·W + l), so each step of the sums is one vector
// operation across candidates; each lane still sums in the order of the definition (oldest
// sample first). gl_blocked adds the block sums of BlockedTail, interleaved the same way.
// Oustaloup keeps one scalar FopidController per lane.
template <std::size_t W>
class LaneControllers {
 public:
  LaneControllers(const Scenario& sc, const Gains* gains, const SimOptions& options, std::size_t n)
      : gl_(options.fractional.method != FractionalMethod::oustaloup) {
    if (!gl_) {
      for (std::size_t l = 0; l < W; ++l) {
        scalar_.emplace_back(sc.robot, gains[l], sc.sample_time_s, options.fractional, n);
      }
      return;
    }
    length_ = options.fractional.method == FractionalMethod::gl
                  ? n
                  : std::min<std::size_t>(n, static_cast<std::size_t>(options.fractional.memory_length));
    kernel_ = std::make_unique_for_overwrite<double[]>(length_ * W);
    for (std::size_t l = 0; l < W; ++l) {
      const std::vector<double> kernel = fused_gl_kernel(gains[l], sc.sample_time_s, length_);
      for (std::size_t j = 0; j < length_; ++j) kernel_[(length_ - 1 - j) * W + l] = kernel[j];
    }
    // Written before read, sample by sample: no need to zero them.
    for (auto& h : history_) h = std::make_unique_for_overwrite<double[]>(n * W);
    if (options.fractional.method == FractionalMethod::gl_blocked) {
      block_ = static_cast<std::size_t>(options.fractional.block_length);
      for (std::size_t l = 0; l < W; ++l) {
        const BlockedTail tail(fused_gl_kernel(gains[l], sc.sample_time_s, n), length_, block_);
        const std::vector<double>& weights = tail.block_weights();
        if (l == 0) block_weights_.assign(weights.size() * W, 0.0);
        for (std::size_t b = 0; b < weights.size(); ++b) block_weights_[b * W + l] = weights[b];
      }
      for (auto& sums : block_sums_) sums.assign(block_weights_.size(), 0.0);
    }
  }

  // u_k for every lane from e_k (channel-major: error[c][l]).
  void update(std::size_t k, const double (&error)[3][W], double (&u)[3][W]) {
    if (!gl_) {
      for (std::size_t l = 0; l < W; ++l) {
        const auto& ul = scalar_[l].update({error[0][l], error[1][l], error[2][l]});
        for (std::size_t c = 0; c < 3; ++c) u[c][l] = ul[c];
      }
      return;
    }
    for (std::size_t c = 0; c < 3; ++c) {
      for (std::size_t l = 0; l < W; ++l) history_[c][k * W + l] = error[c][l];
    }
    const std::size_t terms = std::min(k + 1, length_);
    const double* kernel = kernel_.get() + (length_ - terms) * W;
    const double* hx = history_[0].get() + (k + 1 - terms) * W;
    const double* hy = history_[1].get() + (k + 1 - terms) * W;
    const double* ht = history_[2].get() + (k + 1 - terms) * W;
    double ux[W] = {}, uy[W] = {}, ut[W] = {};
    for (std::size_t i = 0; i < terms; ++i) {
#pragma omp simd
      for (std::size_t l = 0; l < W; ++l) {
        ux[l] += kernel[i * W + l] * hx[i * W + l];
        uy[l] += kernel[i * W + l] * hy[i * W + l];
        ut[l] += kernel[i * W + l] * ht[i * W + l];
      }
    }
    for (std::size_t l = 0; l < W; ++l) {
      u[0][l] = ux[l];
      u[1][l] = uy[l];
      u[2][l] = ut[l];
    }
    if (block_weights_.empty()) return;
    // gl_blocked: block b holds lags [L + b·B, L + (b+1)·B) (the order of BlockedTail::step:
    // sum = (sum + entering) − leaving, with a row of zeros for "nothing leaves yet").
    const std::size_t blocks = block_weights_.size() / W;
    double tail[3][W] = {};
    for (std::size_t b = 0, first = length_; b < blocks && first <= k; ++b, first += block_) {
      const double* weights = block_weights_.data() + b * W;
      for (std::size_t c = 0; c < 3; ++c) {
        double* sums = block_sums_[c].data() + b * W;
        const double* entering = history_[c].get() + (k - first) * W;
        const double* leaving = k >= first + block_ ? history_[c].get() + (k - first - block_) * W : zeros_;
#pragma omp simd
        for (std::size_t l = 0; l < W; ++l) {
          sums[l] = (sums[l] + entering[l]) - leaving[l];
          tail[c][l] += weights[l] * sums[l];
        }
      }
    }
    for (std::size_t c = 0; c < 3; ++c) {
      for (std::size_t l = 0; l < W; ++l) u[c][l] += tail[c][l];
    }
  }

 private:
  bool gl_;
  std::size_t length_ = 0;
  std::unique_ptr<double[]> kernel_;
  std::array<std::unique_ptr<double[]>, 3> history_;
  std::size_t block_ = 0;
  std::vector<double> block_weights_;               // gl_blocked: [block · W + lane]
  std::array<std::vector<double>, 3> block_sums_;  // gl_blocked: sliding sums, same layout
  double zeros_[W] = {};
  std::vector<FopidController> scalar_;
};

bool finite_state(double x, double y, double theta, double v, double omega) {
  return std::isfinite(x) && std::isfinite(y) && std::isfinite(theta) && std::isfinite(v) &&
         std::isfinite(omega);
}

// Simulates gains[0 … count−1] (count <= W) in lock-step; unused lanes repeat gains[0].
template <std::size_t W>
void simulate_lanes(const CompiledScenario& compiled, const Gains* gains, std::size_t count,
                    const SimOptions& options, SimResult* results) {
  const Scenario& sc = compiled.scenario();
  const std::size_t n = compiled.sample_count();
  const double T0 = sc.sample_time_s;
  const double h = T0 / sc.substeps;
  Gains lane_gains[W];
  for (std::size_t l = 0; l < W; ++l) lane_gains[l] = gains[l < count ? l : 0];
  LaneControllers<W> controllers(sc, lane_gains, options, n);
  const Plant plant(sc.robot);
  std::vector<CostAccumulator> costs(W, CostAccumulator(T0, n, options.error_cap));
  bool active[W];
  for (std::size_t l = 0; l < W; ++l) {
    active[l] = l < count;
    if (options.record_trace && l < count) results[l].trace.reserve(n);
  }
  std::size_t active_count = count;
  StateLanes<W> state;
  for (std::size_t l = 0; l < W; ++l) {
    state.x[l] = sc.start.x;
    state.y[l] = sc.start.y;
    state.theta[l] = sc.start.theta;
    state.v[l] = sc.start_speed_m_s;
    state.omega[l] = sc.start_yaw_rate_rad_s;
  }
  double error[3][W], u[3][W], cs[W], sn[W], tau_right[W], tau_left[W];
  for (std::size_t k = 0; k < n && active_count > 0; ++k) {
    const ReferencePoint& ref = compiled.reference(k);
    for (std::size_t l = 0; l < W; ++l) {
      error[0][l] = ref.q[0] - state.x[l];
      error[1][l] = ref.q[1] - state.y[l];
      error[2][l] = wrap_angle(ref.q[2] - state.theta[l]);
      if (!active[l]) continue;
      const bool finite = finite_state(state.x[l], state.y[l], state.theta[l], state.v[l], state.omega[l]);
      if (!finite || error[0][l] * error[0][l] + error[1][l] * error[1][l] >
                         options.error_cap * options.error_cap) {
        costs[l].charge_divergence(k);
        active[l] = false;
        --active_count;
        // A stopped lane goes on as a harmless copy of the start so that no NaN or overflow
        // enters the vector arithmetic of the other lanes' registers.
        state.x[l] = ref.q[0];
        state.y[l] = ref.q[1];
        state.theta[l] = ref.q[2];
        state.v[l] = 0.0;
        state.omega[l] = 0.0;
        error[0][l] = error[1][l] = error[2][l] = 0.0;
        continue;
      }
      costs[l].add(k, {error[0][l], error[1][l], error[2][l]});
    }
    if (active_count == 0) break;
    for (std::size_t l = 0; l < W; ++l) {
      cs[l] = std::cos(state.theta[l]);
      sn[l] = std::sin(state.theta[l]);
    }
    controllers.update(k, error, u);
#pragma omp simd
    for (std::size_t l = 0; l < W; ++l) {
      const WheelTorques tau = computed_torque(sc.robot, ref.ddq[0] + u[0][l], ref.ddq[1] + u[1][l],
                                               ref.ddq[2] + u[2][l], cs[l], sn[l], state.omega[l]);
      tau_right[l] = tau.right;
      tau_left[l] = tau.left;
    }
    if (options.record_trace) {
      for (std::size_t l = 0; l < count; ++l) {
        if (!active[l]) continue;
        results[l].trace.push_back({static_cast<double>(k) * T0, ref.q[0], ref.q[1], ref.q[2],
                                    state.x[l], state.y[l], state.theta[l], error[0][l], error[1][l],
                                    error[2][l], state.v[l], state.omega[l], tau_right[l], tau_left[l]});
      }
    }
    // The state after the last sample enters no cost: skip that integration.
    if (k + 1 < n) {
      plant.advance_lanes<W>(state, cs, sn, tau_right, tau_left, compiled.disturbance_at_sample(k), h,
                             sc.substeps);
    }
  }
  for (std::size_t l = 0; l < count; ++l) {
    results[l].metrics = costs[l].metrics();
    results[l].cost = results[l].metrics.cost(options.criterion);
  }
}

}  // namespace

SimResult simulate(const CompiledScenario& compiled, const Gains& gains, const SimOptions& options) {
  options.validate(compiled.scenario().sample_time_s);
  SimResult result;
  simulate_lanes<1>(compiled, &gains, 1, options, &result);
  return result;
}

void simulate_batch(const CompiledScenario& compiled, std::span<const Gains> gains,
                    const SimOptions& options, std::span<SimResult> results) {
  if (gains.size() != results.size()) {
    throw std::logic_error("simulate_batch: " + std::to_string(gains.size()) + " gains but " +
                           std::to_string(results.size()) + " result slots");
  }
  options.validate(compiled.scenario().sample_time_s);
  for (std::size_t first = 0; first < gains.size(); first += kSimulationLanes) {
    const std::size_t count = std::min(kSimulationLanes, gains.size() - first);
    // A lone candidate (NLopt asks for one point at a time) or a small group (the EA's population
    // shrinks to 4) is not worth eight lanes.
    if (count == 1) {
      simulate_lanes<1>(compiled, gains.data() + first, 1, options, results.data() + first);
    } else if (count <= 4) {
      simulate_lanes<4>(compiled, gains.data() + first, count, options, results.data() + first);
    } else {
      simulate_lanes<kSimulationLanes>(compiled, gains.data() + first, count, options, results.data() + first);
    }
  }
}

}  // namespace fopid
