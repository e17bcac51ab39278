#pragma once
// The program fopid_tune: its commands and flags (CLI11), the parse, and the run of the command
// given. Every error a user can cause ends with one line on stderr and exit status 2; a broken
// internal invariant with "internal error" and status 1; Ctrl-C with status 130.
#include "mpi_startup.hpp"

namespace fopid::cli {

// Runs the command line `argv` (argv[0] the program as typed, which the result files record).
// Returns the exit status, after mpi.finish (every rank ends with it).
int run_program(int argc, char** argv, MpiStartup& mpi);

// The fuzzer's mode (tests/fuzz/): every command parses and checks its flags and reads its
// input files as usual, then stops where its work would begin, returning 0: before any output
// is made (no file written, no folder created), any simulation, or any read of standard input.
// Off by default.
void set_checks_only(bool on);
bool checks_only();

}  // namespace fopid::cli
