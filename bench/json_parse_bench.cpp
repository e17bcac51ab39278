// What the strict JSON reader (src/support/json_reader.cpp) costs against nlohmann's own
// parser: an `eval` batch line of N candidates, and a scenario file. The strict reader builds
// the same document and refuses duplicate keys. Run: build/json_parse_bench (bench/README.md).
#include <benchmark/benchmark.h>

#include <string>

#include <nlohmann/json.hpp>

#include "fopid/model/scenario.hpp"
#include "support/json_reader.hpp"

namespace {

std::string batch_line(std::int64_t candidates) {
  std::string line = "[";
  for (std::int64_t i = 0; i < candidates; ++i) {
    line.append(i > 0 ? ", " : "")
        .append(R"({"Kp": 5.7632, "Ki": 0.005596, "Kd": 3.296, "a": 0.893, "b": 0.394})");
  }
  line.push_back(']');
  return line;
}

std::string scenario_text() { return fopid::scenario_to_json(fopid::builtin_scenario("s_shape")).dump(2); }

void BM_NlohmannParse(benchmark::State& state, const std::string& text) {
  for (auto _ : state) benchmark::DoNotOptimize(nlohmann::json::parse(text));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(text.size()));
}

void BM_StrictParse(benchmark::State& state, const std::string& text) {
  for (auto _ : state) benchmark::DoNotOptimize(fopid::parse_json_text(text, "bench"));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(text.size()));
}

const std::string kBatch = batch_line(10000);  // 690 kB, one eval line of 10^4 candidates
const std::string kScenario = scenario_text();

BENCHMARK_CAPTURE(BM_NlohmannParse, eval_batch_10000, kBatch)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_StrictParse, eval_batch_10000, kBatch)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_NlohmannParse, scenario_s_shape, kScenario)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_StrictParse, scenario_s_shape, kScenario)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
