#include "fopid/tuning/study.hpp"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <exception>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "fopid/support/errors.hpp"
#include "fopid/tuning/checkpoint.hpp"
#include "fopid/tuning/optimizer_registry.hpp"
#include "fopid/tuning/tuning.hpp"
#include "fopid/tuning/tuning_problem.hpp"
#include "support/text.hpp"

namespace fopid {

namespace {

bool valid_variant_name(const std::string& name) {
  if (name.empty()) return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
  });
}

std::string variant_names_list() {
  std::string names;
  for (const StudyVariant& v : named_variants()) names += (names.empty() ? "" : ", ") + v.name;
  return names;
}

}  // namespace

const std::vector<StudyVariant>& named_variants() {
  static const std::vector<StudyVariant> variants = [] {
    const auto fix = [](const std::string& text) { return parse_fixed_parameters(text, "variant"); };
    return std::vector<StudyVariant>{{"fopid", {}},
                                     {"pid", fix("a=1,b=1")},
                                     {"pd_b", fix("Ki=0,a=1")},
                                     {"pi_a", fix("Kd=0,b=1")}};
  }();
  return variants;
}

std::vector<StudyVariant> parse_study_variants(const std::string& text, const std::string& where) {
  if (trim(text).empty()) {
    throw InputError(where + " = \"\": expected NAME:FIXES;... (e.g. pid:a=1,b=1;fopid:)");
  }
  std::vector<StudyVariant> variants;
  for (const std::string& raw : split(text, ';')) {
    const std::string item = trim(raw);
    if (item.empty()) throw InputError(where + " = \"" + text + "\": an empty variant (two ';' in a row, or one at an end)");
    const auto colon = item.find(':');
    const std::string name = trim(item.substr(0, colon));
    if (!valid_variant_name(name)) {
      throw InputError(where + " variant \"" + name +
                       "\": a name must be lower-case letters, digits and _");
    }
    for (const StudyVariant& v : variants) {
      if (v.name == name) throw InputError(where + " variant \"" + name + "\": given twice");
    }
    StudyVariant variant{name, {}};
    if (colon == std::string::npos) {
      const auto known = std::find_if(named_variants().begin(), named_variants().end(),
                                      [&](const StudyVariant& v) { return v.name == name; });
      if (known == named_variants().end()) {
        throw InputError(where + " = \"" + name + "\": unknown variant (expected NAME:FIXES, e.g. " +
                         name + ":a=1, or one of: " + variant_names_list() + ")");
      }
      variant = *known;
    } else {
      variant.fixed = parse_fixed_parameters(item.substr(colon + 1), where + " variant " + name);
    }
    variants.push_back(variant);
  }
  return variants;
}

std::int64_t StudyJob::run_count() const {
  return static_cast<std::int64_t>(optimizers.size()) *
         static_cast<std::int64_t>(std::max<std::size_t>(1, variants.size())) * seeds;
}

void StudyJob::validate() const {
  if (seeds < 1 || seeds > kMaxStudySeeds) {
    throw InputError("StudyJob::seeds = " + std::to_string(seeds) + ": must be in [1, " +
                     std::to_string(kMaxStudySeeds) + "]");
  }
  if (seed_base > UINT64_MAX - static_cast<std::uint64_t>(seeds - 1)) {
    throw InputError("StudyJob::seed_base = " + std::to_string(seed_base) +
                     ": the last seed (seed_base + seeds - 1) must be <= 18446744073709551615");
  }
  if (optimizers.empty()) throw InputError("StudyJob::optimizers: empty (no optimiser to run)");
  make_optimizers(optimizers, "StudyJob::optimizers");
  if (plant) {
    validate_plant_study();
    return;
  }
  // Every run's job as tune checks it (bounds, options, initial point inside the fixed box, the
  // robust settings and their set against the scenarios).
  for (const StudyRunSpec& spec : plan_study(*this)) {
    TuneJob tune;
    tune.scenarios = scenarios;
    tune.bounds = spec.bounds;
    tune.run = spec.run;
    tune.optimizers = {spec.optimizer};
    tune.threads = threads;
    tune.robust = robust;
    tune.validate();
  }
}

void StudyJob::validate_plant_study() const {
  if (!variants.empty() && plant->options.controller.form != SisoControllerForm::fopid) {
    throw InputError("StudyJob::variants = " + variants.front().name + ": with a plant, variants fix fopid's Kp, Ki, "
                     "Kd, a, b; the controller is " + std::string(to_string(plant->options.controller.form)) +
                     ", whose parameters have other names (hold them at values in the job's box instead)");
  }
  // What tune --plant checks before its search (the problem checks the rest when it is made).
  plant->options.validate();
  plant->constraints.validate();
  if (plant->robust) plant->robust->validate();
  resolve_thread_count(threads, "StudyJob::threads");
  for (const StudyRunSpec& spec : plan_study(*this)) spec.run.validate();
}

std::string study_group_name(const StudyJob& job, const std::string& optimizer,
                             const std::string& variant) {
  if (job.variants.empty()) return optimizer;
  if (job.optimizers.size() == 1) return variant;
  return variant + "/" + optimizer;
}

std::vector<StudyRunSpec> plan_study(const StudyJob& job) {
  std::vector<StudyVariant> variants = job.variants;
  if (variants.empty()) variants.push_back({"", {}});
  std::vector<StudyRunSpec> plan;
  for (const std::string& optimizer : job.optimizers) {
    for (const StudyVariant& variant : variants) {
      const std::string where = variant.name.empty() ? "StudyJob::fixed" : "StudyJob::variants " + variant.name;
      const FixedParameters fixed = job.fixed.merged_with(variant.fixed, where);
      Bounds bounds = job.bounds;
      fixed.apply_to_bounds(bounds, where);
      RunOptions run = job.run;
      if (run.initial) run.initial = fixed.apply_to_point(*run.initial);
      for (int k = 0; k < job.seeds; ++k) {
        run.seed = job.seed_base + static_cast<std::uint64_t>(k);
        plan.push_back({optimizer, variant.name, study_group_name(job, optimizer, variant.name),
                        run.seed, bounds, run});
      }
    }
  }
  return plan;
}

namespace {

// The problem of one run, on `threads` threads: its box is the run's (the variants' fixes
// differ); a robust study's draws are the job's, whatever the run's seed.
std::unique_ptr<Problem> run_problem(const StudyJob& job, const StudyRunSpec& spec, int threads) {
  if (job.plant) {
    return std::make_unique<PlantTuningProblem>(job.plant->scenarios, job.plant->options, spec.bounds, spec.run.budget,
                                                threads, job.plant->constraints, job.plant->robust);
  }
  if (job.robust) {
    return std::make_unique<TuningProblem>(job.scenarios, job.simulation, spec.bounds, spec.run.budget, threads,
                                           *job.robust, job.draw_seed());
  }
  return std::make_unique<TuningProblem>(job.scenarios, job.simulation, spec.bounds, spec.run.budget, threads);
}

// One run's observer: the job's stop requests and end-of-run reports, one thread at a time.
class SerialisedObserver final : public RunObserver {
 public:
  SerialisedObserver(RunObserver* job_observer, std::mutex& mutex)
      : job_observer_(job_observer), mutex_(mutex) {}

  bool stop_requested() override {
    if (job_observer_ == nullptr) return false;
    const std::lock_guard<std::mutex> lock(mutex_);
    return job_observer_->stop_requested();
  }
  void run_finished(const RunResult& result) override {
    if (job_observer_ == nullptr) return;
    const std::lock_guard<std::mutex> lock(mutex_);
    job_observer_->run_finished(result);
  }

 private:
  RunObserver* job_observer_;
  std::mutex& mutex_;
};

// A run's result as numbers for the way between ranks: the checkpoint's JSON text of a finished
// run (every field bit for bit), its byte count first, then 6 bytes a number (a double holds any
// whole number below 2^53 exactly).
constexpr std::size_t kBytesPerNumber = 6;

std::vector<double> pack_text(const std::string& text) {
  std::vector<double> numbers = {static_cast<double>(text.size())};
  for (std::size_t i = 0; i < text.size(); i += kBytesPerNumber) {
    std::uint64_t word = 0;
    for (std::size_t b = 0; b < kBytesPerNumber && i + b < text.size(); ++b) {
      word |= static_cast<std::uint64_t>(static_cast<unsigned char>(text[i + b])) << (8 * b);
    }
    numbers.push_back(static_cast<double>(word));
  }
  return numbers;
}

std::string unpack_text(std::span<const double> numbers) {
  const double bytes = numbers[0];
  const bool in_range = bytes >= 0.0 && bytes <= static_cast<double>(numbers.size() * kBytesPerNumber);
  const std::size_t size = in_range ? static_cast<std::size_t>(bytes) : 0;
  if (!in_range || numbers.size() != 1 + (size + kBytesPerNumber - 1) / kBytesPerNumber) {
    throw std::invalid_argument("study: a run's answer has " + std::to_string(numbers.size()) +
                                " numbers, not those of " + std::to_string(size) + " bytes");
  }
  std::string text(size, '\0');
  for (std::size_t i = 0; i < size; ++i) {
    const auto word = static_cast<std::uint64_t>(numbers[1 + i / kBytesPerNumber]);
    text[i] = static_cast<char>((word >> (8 * (i % kBytesPerNumber))) & 0xffu);
  }
  return text;
}

// The study's runs as work items (work_batch.hpp): item i is plan[i], run on one thread on its
// own TuningProblem. A run cut short by a stop, or not started after it, has no result.
class StudyBatch final : public WorkBatch {
 public:
  StudyBatch(const StudyJob& job, const std::vector<StudyRunSpec>& plan, RunObserver* observer)
      : job_(job), plan_(plan), observer_(observer), results_(plan.size()) {}

  std::size_t item_count() const override { return plan_.size(); }
  double estimated_cost(std::size_t item) const override { return static_cast<double>(plan_[item].run.budget); }
  void run(std::size_t item) override {
    if (cancelled()) return;
    const StudyRunSpec& spec = plan_[item];
    const std::unique_ptr<Problem> problem = run_problem(job_, spec, 1);
    RunResult result = make_optimizer(spec.optimizer)->run(*problem, spec.run, observer_);
    if (result.stop_reason == StopReason::interrupted) {
      stopped_.store(true);
      return;
    }
    results_[item] = std::move(result);
  }
  std::size_t result_size(std::size_t item) const override { return text_of(item).size(); }
  void write_result(std::size_t item, std::span<double> out) const override {
    const std::vector<double> numbers = text_of(item);
    std::copy(numbers.begin(), numbers.end(), out.begin());
  }
  void read_result(std::size_t item, std::span<const double> in) override {
    if (in.empty()) return;  // the run did not finish there
    results_[item] = run_result_from_json(nlohmann::json::parse(unpack_text(in)), "study run " + std::to_string(item));
    if (observer_ != nullptr) observer_->run_finished(*results_[item]);
  }
  std::vector<double> description() const override { return {static_cast<double>(plan_.size())}; }
  bool cancelled() const override {
    return stopped_.load() || (observer_ != nullptr && observer_->stop_requested());
  }

  std::vector<std::optional<RunResult>>& results() { return results_; }

 private:
  std::vector<double> text_of(std::size_t item) const {
    return results_[item] ? pack_text(run_result_to_json(*results_[item]).dump()) : std::vector<double>{};
  }

  const StudyJob& job_;
  const std::vector<StudyRunSpec>& plan_;
  RunObserver* observer_;
  std::vector<std::optional<RunResult>> results_;
  std::atomic<bool> stopped_{false};
};

// The study over job.evaluator (MPI ranks): every run one item.
StudyOutcome run_study_over_evaluator(const StudyJob& job, const std::vector<StudyRunSpec>& plan) {
  StudyOutcome outcome;
  outcome.planned_runs = static_cast<std::int64_t>(plan.size());
  outcome.threads = job.evaluator->threads();
  outcome.ranks = job.evaluator->ranks();
  outcome.parallel_runs = static_cast<int>(
      std::min<std::int64_t>(static_cast<std::int64_t>(outcome.threads) * outcome.ranks, outcome.planned_runs));
  outcome.threads_per_run = 1;
  std::mutex observer_mutex;
  SerialisedObserver observer(job.observer, observer_mutex);
  StudyBatch batch(job, plan, &observer);
  job.evaluator->run(batch);
  for (std::size_t i = 0; i < plan.size(); ++i) {
    if (batch.results()[i]) outcome.runs.push_back({plan[i], std::move(*batch.results()[i])});
  }
  outcome.interrupted = outcome.runs.size() < plan.size();
  return outcome;
}

}  // namespace

StudyWorkSource::StudyWorkSource(StudyJob job) : job_(std::move(job)), plan_(plan_study(job_)) {
  job_.observer = nullptr;  // a worker's runs answer to rank 0, which stops handing them out
  job_.evaluator = nullptr;
}

std::unique_ptr<WorkBatch> StudyWorkSource::rebuild(std::span<const double> description) const {
  if (description.size() != 1 || description[0] != static_cast<double>(plan_.size())) {
    throw std::invalid_argument("study: rank 0's study is not the one this rank planned (" +
                                std::to_string(plan_.size()) + " runs)");
  }
  return std::make_unique<StudyBatch>(job_, plan_, nullptr);
}

StudyOutcome run_study_job(const StudyJob& job) {
  job.validate();
  const std::vector<StudyRunSpec> plan = plan_study(job);
  if (job.evaluator != nullptr) return run_study_over_evaluator(job, plan);
  StudyOutcome outcome;
  outcome.planned_runs = static_cast<std::int64_t>(plan.size());
  outcome.threads = resolve_thread_count(job.threads, "StudyJob::threads");
  outcome.parallel_runs = static_cast<int>(std::min<std::size_t>(outcome.threads, plan.size()));
  outcome.threads_per_run = std::max(1, outcome.threads / outcome.parallel_runs);

  std::vector<std::optional<RunResult>> results(plan.size());
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stopped{false};
  std::mutex observer_mutex;
  std::mutex error_mutex;
  std::exception_ptr error;
  const auto worker = [&] {
    try {
      while (!stopped.load()) {
        const std::size_t index = next.fetch_add(1);
        if (index >= plan.size()) return;
        const StudyRunSpec& spec = plan[index];
        const std::unique_ptr<Problem> problem = run_problem(job, spec, outcome.threads_per_run);
        SerialisedObserver observer(job.observer, observer_mutex);
        RunResult result = make_optimizer(spec.optimizer)->run(*problem, spec.run, &observer);
        if (result.stop_reason == StopReason::interrupted) {
          stopped.store(true);
          return;
        }
        results[index] = std::move(result);
      }
    } catch (...) {
      const std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
      stopped.store(true);
    }
  };
  std::vector<std::thread> workers;
  for (int w = 1; w < outcome.parallel_runs; ++w) workers.emplace_back(worker);
  worker();
  for (std::thread& t : workers) t.join();
  if (error) std::rethrow_exception(error);

  for (std::size_t i = 0; i < plan.size(); ++i) {
    if (results[i]) outcome.runs.push_back({plan[i], std::move(*results[i])});
  }
  outcome.interrupted = outcome.runs.size() < plan.size();
  return outcome;
}

std::vector<StudyRun> study_runs(const StudyOutcome& outcome) {
  std::vector<StudyRun> runs;
  for (const StudyRunOutcome& r : outcome.runs) {
    if (r.result.evaluations == 0) continue;
    StudyRun run{r.spec.group, r.spec.seed, r.result.evaluations, r.spec.run.budget,
                 r.result.best_cost, r.result.best_point, {}};
    for (const HistoryEntry& h : r.result.history) run.history.push_back({h.evaluation, h.best_cost});
    runs.push_back(std::move(run));
  }
  return runs;
}

std::string study_reference(const StudyJob& job) {
  const auto has = [](const auto& list, const std::string& name, auto key) {
    return std::any_of(list.begin(), list.end(), [&](const auto& x) { return key(x) == name; });
  };
  const auto same = [](const std::string& s) { return s; };
  const std::string optimizer =
      has(job.optimizers, "ea", same) || job.optimizers.empty() ? "ea" : job.optimizers.front();
  std::string variant;
  if (!job.variants.empty()) {
    variant = has(job.variants, "fopid", [](const StudyVariant& v) { return v.name; })
                  ? "fopid"
                  : job.variants.front().name;
  }
  return study_group_name(job, optimizer, variant);
}

}  // namespace fopid
