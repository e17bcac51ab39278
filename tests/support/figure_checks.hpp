#pragma once
// Shared by the tests of the figures (plots.hpp, study_figures.hpp): whether gnuplot is there,
// and what a PNG file starts with.
#include <gtest/gtest.h>

#include <string>

#include "fopid/outputs/plots.hpp"
#include "fopid/support/errors.hpp"

namespace fopid::testing_support {

inline bool have_gnuplot() {
  try {
    require_gnuplot("gnuplot");
    return true;
  } catch (const InputError&) {
    return false;
  }
}

// A PNG signature and more than a header's worth of bytes.
inline bool is_png(const std::string& bytes) {
  static const std::string magic = "\x89PNG\r\n\x1a\n";
  return bytes.size() > 1000 && bytes.compare(0, magic.size(), magic) == 0;
}

}  // namespace fopid::testing_support

#define SKIP_WITHOUT_GNUPLOT()                   \
  if (!::fopid::testing_support::have_gnuplot()) \
  GTEST_SKIP() << "gnuplot not found on PATH (Debian: apt-get install gnuplot-nox)"
