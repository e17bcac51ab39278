#pragma once
// The deployability verdict (tuning/deployability.hpp) in words, one text for every place that
// shows it: the terminal after Table 1 (tune) or after the tables of analyze and simulate,
// --markdown, and the report.
//
// Terminal:
//   Deployability of the optimum (ea): NOT DEPLOYABLE, 9 of 19 checks fail (docs/deploying.md)
//     FAIL  inside the box: 0 (at least 0.01): Kp = 20 at its upper bound 20, ...
//     ...
//     ok    peak torque after settling: 0.0555 N m (at most 0.5): ...
// the failed checks first, each with its value, rule and limit, and the finding in one sentence.
#include <optional>
#include <string>

#include "fopid/outputs/result_file.hpp"
#include "fopid/tuning/deployability.hpp"

namespace fopid {

// "Deployability of <subject>: DEPLOYABLE, every one of 19 checks passes" or "...: NOT
// DEPLOYABLE, 9 of 19 checks fail", then one line a check.
std::string deployability_text(const Deployability& verdict, const std::string& subject);
// The same as Markdown: a heading line in bold and a table | check | value | rule | result |
// finding |.
std::string deployability_markdown(const Deployability& verdict, const std::string& subject);
// The verdict of a result's optimum: the one it records, or for a complete result written before
// the verdict existed, judged here with the default thresholds from what the file records (its
// optimum, box, settings and held-out score). None for an interrupted result.
std::optional<Deployability> result_verdict(const ResultFile& result);

// What `tune` prints after Table 1 (and --markdown writes after it) for a result: the optimum's
// verdict in full; one line for each other run's optimum and, in a robust result, each other
// validated gain set ("crs2 optimum: not deployable, 8 of 19 checks fail: inside the box, ...");
// "no feasible point found" for a constrained job none of whose runs met its constraints; and for
// an interrupted job (no verdict) the line that says why there is none; then, for a robust result,
// the validated gain sets side by side as a Markdown table (held-out scores, margins, probes,
// torque, steady error, verdict). (How to get gains that are deployable is the program's to say:
// its flag.)
std::string result_verdict_text(const ResultFile& result);
std::string result_verdict_markdown(const ResultFile& result);
// "no feasible point found": what a constrained run whose best point breaks its constraints
// reports instead of an optimum, with the least infeasible point's violation.
std::string infeasible_text(const std::string& optimizer, double violation);

}  // namespace fopid
