#pragma once
// What a libFuzzer target of the project checks of every input: that a loader answers a bad input
// with an InputError and nothing else, and that a broken property aborts the run (libFuzzer
// then keeps the input).
#include <cstdio>
#include <cstdlib>
#include <exception>

#include "fopid/support/errors.hpp"

namespace fopid::fuzzing {

template <typename Load>
void expect_only_input_errors(const char* what, Load load) {
  try {
    load();
  } catch (const InputError&) {
    // the expected answer to a bad input
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s threw something else than InputError: %s\n", what, e.what());
    std::abort();
  } catch (...) {
    std::fprintf(stderr, "%s threw something else than an exception\n", what);
    std::abort();
  }
}

[[noreturn]] inline void broken(const char* what) {
  std::fprintf(stderr, "%s\n", what);
  std::abort();
}

}  // namespace fopid::fuzzing
