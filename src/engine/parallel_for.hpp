#pragma once
// body(i) for i = 0 … count−1 on `threads` OpenMP threads (dynamic schedule, one index at a
// time); the first exception a body threw is rethrown once all threads are done (an exception
// must not leave an OpenMP region).
#include <cstddef>
#include <exception>

#include <omp.h>

namespace fopid {

template <typename Body>
void parallel_for(std::size_t count, int threads, Body body) {
  std::exception_ptr error;
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (std::size_t i = 0; i < count; ++i) {
    try {
      body(i);
    } catch (...) {
#pragma omp critical(fopid_parallel_error)
      if (!error) error = std::current_exception();
    }
  }
  if (error) std::rethrow_exception(error);
}

}  // namespace fopid
