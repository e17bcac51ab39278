#pragma once
// One task on a transfer-function plant (docs/plants.md): the plant, a unit step — of the
// reference (`setpoint`) or of a load at the plant's input (`load`) — and the time grid on which
// the closed loop is simulated, t_n = n h for n = 0 … steps.
//
// The default grid (siso_timing) comes from the plant's time scale τ = τ_d + L, τ_d the largest
// |a_i/a_low|^(1/(α_i − α_low)) over the denominator's terms above its lowest one a_low s^α_low
// (the corners of its dynamics: T for T s + 1, the sum of the time constants' largest for a
// cascade, T^(1/α) for T s^α + 1), or 1 s if the plant has neither dynamics nor dead time:
// horizon 20 τ, step horizon/4000, reduced to L/m for the smallest whole m that makes the dead
// time a whole number of steps; the horizon is then rounded up to a whole number of steps. Given
// values replace the defaults and must themselves make L and the horizon whole numbers of steps.
//
// CompiledSisoScenario holds what does not depend on the controller: the plant's discrete
// sections (the second-order convolution quadrature of convolution_quadrature.hpp), the dead time
// in steps and the steps' samples. A polynomial with whole exponents only is factored into real
// first- and second-order sections (its roots paired, complex ones with their conjugates), which
// keeps the recursion well conditioned at any degree; one with a non-integer exponent is one
// section, its weights over the whole run (full memory).
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fopid/model/siso_plant.hpp"

namespace fopid {

enum class SisoTask { setpoint, load };

std::string_view to_string(SisoTask task);
// Throws InputError "<where> = "x": unknown task (expected one of: setpoint, load)".
SisoTask siso_task_from_string(const std::string& name, const std::string& where);
const std::vector<std::string>& siso_task_names();

inline constexpr std::size_t kDefaultSisoSteps = 4000;
// The full-memory sums cost O(steps²) a run: 10⁵ steps are some 10 s of one core a candidate.
inline constexpr std::size_t kMaxSisoSteps = 100000;
inline constexpr double kDefaultHorizonTimeScales = 20.0;

// τ of the file comment, s.
double plant_time_scale_s(const TransferFunction& plant);
// The horizon without --horizon: kDefaultHorizonTimeScales τ, s.
double default_horizon_s(const TransferFunction& plant);

struct SisoTiming {
  double sample_time_s = 0.0;  // h
  std::size_t steps = 0;       // the grid is t_0 = 0 … t_steps = horizon
  double horizon_s() const { return static_cast<double>(steps) * sample_time_s; }
};

// The grid of the file comment; `horizon_s` and `sample_time_s` replace the defaults. Throws
// InputError "sample_time_s = 0.3: the dead time 1.93 s must be a whole number of steps", or for
// a horizon that is not a whole number of given steps, or more than kMaxSisoSteps steps.
SisoTiming siso_timing(const TransferFunction& plant, std::optional<double> horizon_s = std::nullopt,
                       std::optional<double> sample_time_s = std::nullopt);

struct SisoScenario {
  SisoPlant plant;
  SisoTask task = SisoTask::setpoint;
  SisoTiming timing;

  std::size_t delay_steps() const;  // L / h, whole
  // Throws InputError: the plant's rules, a step > 0 that makes L whole, 1 … kMaxSisoSteps steps.
  void validate(const std::string& where) const;
};

SisoScenario make_siso_scenario(SisoPlant plant, SisoTask task, std::optional<double> horizon_s = std::nullopt,
                                std::optional<double> sample_time_s = std::nullopt);

// One factor of the discrete plant: Σ_k output_k x_{n−k} = Σ_k input_k w_{n−k}, w its input and
// x its output; output[0] ≠ 0.
struct PlantSection {
  std::vector<double> input;
  std::vector<double> output;
};

class CompiledSisoScenario {
 public:
  // Throws InputError for a bad scenario, or when the step makes the discrete plant singular (its
  // denominator vanishes at s = 3/(2h): an unstable pole exactly there).
  explicit CompiledSisoScenario(SisoScenario scenario);

  const SisoScenario& scenario() const { return scenario_; }
  double sample_time_s() const { return scenario_.timing.sample_time_s; }
  std::size_t samples() const { return scenario_.timing.steps + 1; }  // n = 0 … steps
  std::size_t delay_steps() const { return delay_steps_; }
  // From the plant's input (delayed by delay_steps) to its output, in order.
  const std::vector<PlantSection>& sections() const { return sections_; }
  // The steps as sampled: the reference r_n and the load d_n, 1 from n = 1 on for the task's step
  // and 1/2 at n = 0, the mean of its jump (which keeps the quadrature second order).
  double reference(std::size_t n) const;
  double load(std::size_t n) const;

 private:
  SisoScenario scenario_;
  std::size_t delay_steps_ = 0;
  std::vector<PlantSection> sections_;
};

}  // namespace fopid
