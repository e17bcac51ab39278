#pragma once
// The paper's Table 1 for a result file, one text for every place that shows it: the table
// `fopid_tune tune` prints, `--markdown`, and `fopid_tune report`.
//
//   | Parameter | Kp | Ki | Kd | a | b | cost (IAE, 5 scenarios) |
//   | Initial value | 1 | 1 | 1 | 0.7 | 0.1 | 6770.71 (diverges) |
//   | Optimal value (ea) | 20 | 5 | 9.50682 | 4.85e-16 | 0.67235 | **12.3247** |
//   | Best so far (crs2), interrupted after 1421 of 4000 evaluations | ... | 12.5 |
//   | Paper's optimum | 5.7632 | 0.005596 | 3.296 | 0.893 | 0.394 | 31.3482 |
//
//   Interrupted: crs2 stopped after 1421 of 4000 evaluations; isres and esch did not run.
//
// Numbers with six significant digits (the file keeps them all); the best run's cost in bold;
// "(diverges)" after the cost of gains that diverge on at least one scenario, found by
// re-simulating the row's gains on the scenarios and settings the file records; the line under
// the table only for an interrupted result (result_status.hpp).
#include <string>

#include "fopid/outputs/result_file.hpp"

namespace fopid {

// Throws InputError for settings the simulator refuses (not for a file read_result_file took).
std::string table1_markdown(const ResultFile& result);

}  // namespace fopid
