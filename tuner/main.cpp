// fopid_tune: the command-line program (program.hpp), started under an MPI launcher or not.
#include "mpi_startup.hpp"
#include "program.hpp"

int main(int argc, char** argv) {
  fopid::cli::MpiStartup mpi(argc, argv);
  return fopid::cli::run_program(argc, argv, mpi);
}
