#pragma once
// NLopt's derivative-free algorithms behind the Optimizer interface: three global, stochastic ones
//   "crs2"   GN_CRS2_LM, controlled random search with local mutation (Kaelo & Ali 2006);
//   "isres"  GN_ISRES, improved stochastic ranking evolution strategy (Runarsson & Yao 2005);
//   "esch"   GN_ESCH, the evolutionary strategy of da Silva Santos et al. (2010);
// and two local ones, the methods FOMCON tunes with (MATLAB's fminsearch is Nelder-Mead):
//   "neldermead"  LN_NELDERMEAD, Nelder & Mead's simplex with NLopt's bound handling;
//   "sbplx"       LN_SBPLX, Rowan's subplex (Nelder-Mead on subspaces).
// The local ones start from RunOptions::start_point; they have no population (RunResult::population
// is 1 and RunOptions::population is not used). When one converges before the budget (NLopt
// returns a success code, or roundoff_limited, after new evaluations), it is started again from
// a point uniform in the box, RandomSearch::point(bounds, seed, restart number) (random_search.hpp),
// so the budget is spent exactly and the same seed restarts at the same points; RunResult::details
// "restarts" counts these restarts.
//
// NLopt asks for one point at a time; each goes to Problem::evaluate alone (the problem runs
// that point's scenarios in parallel). The search box is problem.bounds(); NLopt's points are
// clamped into it before evaluation, since its arithmetic may step out by rounding. The start
// point is RunOptions::start_point, and all three algorithms evaluate it first. NLopt's own
// generator is seeded with nlopt::srand(RunOptions::seed) at the start of every run, so the
// same seed gives the same run. RunOptions::population > 0 sets NLopt's population (crs2 needs
// at least the number of free parameters + 1); otherwise NLopt takes its own default, which
// RunResult::population records: 10 (n + 1) for crs2 and 20 (n + 1) for isres, n the number of
// parameters whose bounds differ (NLopt drops the fixed ones), and 40 parents for esch.
//
// The run spends exactly the budget: maxeval is the remaining budget, and should a global
// algorithm return earlier with success (it does so after one evaluation when every bound is
// fixed, lower == upper), it is started again from the best point with what remains. It stops earlier only
// when Problem::stop_requested() (StopReason::interrupted) or NLopt ends without a new
// evaluation: converged (a success code), roundoff_limited, out_of_memory, or failed (with
// NLopt's message). RunResult::details holds NloptDetails: the raw nlopt_result of the last
// NLopt call: 5, NLOPT_MAXEVAL_REACHED, when the budget is spent as planned; -5,
// NLOPT_FORCED_STOP, after a stop request, and also when crs2's local mutation asks for a point
// past maxeval (it tries a second point after a failed trial before it checks maxeval), which
// the objective refuses: the budget is then spent exactly all the same.
//
// GenerationStats: the sequential evaluations are grouped in blocks of kEvaluationsPerBlock
// (the last block may be shorter); each block is one "generation" for the run's observer. NLopt
// keeps its state inside the library, where it cannot be saved: these runs cannot be resumed.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "fopid/tuning/optimizer.hpp"
#include "fopid/tuning/problem.hpp"
#include "fopid/tuning/run_result.hpp"

namespace fopid {

enum class NloptAlgorithm { crs2, isres, esch, neldermead, sbplx };

// What only an NLopt run has: the raw nlopt_result of its last NLopt call. In RunResult::details
// (and the files) as {"nlopt_result": "maxeval_reached", "nlopt_result_code": 5}.
struct NloptDetails {
  int result_code = 0;

  // NLopt's name of the code, lower case without the NLOPT_ prefix ("maxeval_reached");
  // "unknown" for a code NLopt does not define.
  std::string result_name() const;
  nlohmann::json to_json() const;
  // The details of an NLopt run's result. Throws std::logic_error if `result` has none.
  static NloptDetails of(const RunResult& result);
};

// How an NLopt run ends when NLopt returned `result_code` without a new evaluation (neither the
// budget spent nor a stop requested): converged for a success code, roundoff_limited,
// out_of_memory, or failed with `message` (NLopt's own, if it gave one). Details not set.
SearchEnd nlopt_search_end(int result_code, const std::string& message);
// The code of NLopt's result named `name` as NloptDetails::result_name gives it; nullopt for
// any other text.
std::optional<int> nlopt_result_code_of(std::string_view name);

class NloptOptimizer final : public Optimizer {
 public:
  static constexpr std::int64_t kEvaluationsPerBlock = 50;

  explicit NloptOptimizer(NloptAlgorithm algorithm) : algorithm_(algorithm) {}
  std::string name() const override;  // "crs2", "isres", "esch", "neldermead" or "sbplx"
  std::int64_t population(const RunOptions& options, const Bounds& bounds) const override;

 private:
  bool is_local() const;  // neldermead and sbplx
  // Throws InputError for the settings NLopt rejects (an invalid population), naming
  // RunOptions::population; rethrows whatever Problem::evaluate throws, unchanged.
  SearchEnd search(Problem& problem, const RunOptions& options, GenerationLog& log) override;

  NloptAlgorithm algorithm_;
};

}  // namespace fopid
