#pragma once
// Shared by the tests of the figures (plots.hpp, study_figures.hpp, loop_figures.hpp): whether
// gnuplot is there, and a PNG decoded to its pixels (zlib's inflate and CRC-32), so that a test
// checks what a figure shows: that it decodes whole, its size (given, or its SVG twin's), that it
// is not blank, and which line colours it draws.
#include <gtest/gtest.h>
#include <zlib.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <string>
#include <vector>

#include "fopid/outputs/plots.hpp"
#include "fopid/support/errors.hpp"
#include "support/test_support.hpp"

namespace fopid::testing_support {

inline bool have_gnuplot() {
  try {
    require_gnuplot("gnuplot");
    return true;
  } catch (const InputError&) {
    return false;
  }
}

using Rgb = std::array<std::uint8_t, 3>;

struct DecodedPng {
  std::string error;  // empty when decoded
  std::uint32_t width = 0, height = 0;
  std::vector<Rgb> pixels;  // row by row; an alpha channel is dropped
};

// Decodes a non-interlaced 8-bit PNG of colour type 0 (grey), 2 (RGB), 3 (palette), 4 (grey and
// alpha) or 6 (RGBA): every chunk's CRC checked, IDAT inflated to exactly the size the header
// implies, each row's filter undone.
inline DecodedPng decode_png(const std::string& bytes) {
  DecodedPng out;
  const auto fail = [&out](const std::string& what) {
    out.error = what;
    out.pixels.clear();
    return out;
  };
  if (bytes.size() < 8 || bytes.compare(0, 8, "\x89PNG\r\n\x1a\n") != 0) return fail("no PNG signature");
  const auto u32 = [&bytes](std::size_t at) {
    return (std::uint32_t(std::uint8_t(bytes[at])) << 24) | (std::uint32_t(std::uint8_t(bytes[at + 1])) << 16) |
           (std::uint32_t(std::uint8_t(bytes[at + 2])) << 8) | std::uint32_t(std::uint8_t(bytes[at + 3]));
  };
  int colour_type = -1;
  std::vector<Rgb> palette;
  std::string idat;
  bool ended = false;
  for (std::size_t at = 8; at < bytes.size() && !ended;) {
    if (at + 12 > bytes.size()) return fail("truncated chunk header");
    const std::uint32_t length = u32(at);
    if (at + 12 + std::size_t(length) > bytes.size()) return fail("truncated chunk");
    const std::string type = bytes.substr(at + 4, 4);
    const std::string data = bytes.substr(at + 8, length);
    const auto crc = crc32(crc32(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(bytes.data() + at + 4), length + 4);
    if (crc != u32(at + 8 + length)) return fail("bad CRC in " + type);
    if (type == "IHDR") {
      out.width = u32(at + 8);
      out.height = u32(at + 12);
      if (data[8] != 8) return fail("bit depth " + std::to_string(int(data[8])) + " (only 8 is decoded)");
      colour_type = data[9];
      if (data[12] != 0) return fail("interlaced");
    } else if (type == "PLTE") {
      for (std::size_t i = 0; i + 2 < data.size(); i += 3) {
        palette.push_back({std::uint8_t(data[i]), std::uint8_t(data[i + 1]), std::uint8_t(data[i + 2])});
      }
    } else if (type == "IDAT") {
      idat += data;
    } else if (type == "IEND") {
      ended = true;
    }
    at += 12 + length;
  }
  if (!ended) return fail("no IEND");
  const int channels = colour_type == 0 ? 1 : colour_type == 2 ? 3 : colour_type == 3 ? 1 : colour_type == 4 ? 2
                       : colour_type == 6 ? 4 : 0;
  if (channels == 0) return fail("colour type " + std::to_string(colour_type));
  if (out.width == 0 || out.height == 0) return fail("empty image");
  const std::size_t stride = std::size_t(out.width) * channels;
  std::vector<std::uint8_t> raw(std::size_t(out.height) * (stride + 1));
  uLongf size = raw.size();
  if (uncompress(raw.data(), &size, reinterpret_cast<const Bytef*>(idat.data()), idat.size()) != Z_OK ||
      size != raw.size()) {
    return fail("IDAT does not inflate to " + std::to_string(raw.size()) + " bytes");
  }
  std::vector<std::uint8_t> previous(stride, 0), row(stride);
  for (std::uint32_t y = 0; y < out.height; ++y) {
    const std::uint8_t* line = raw.data() + std::size_t(y) * (stride + 1);
    const int filter = line[0];
    for (std::size_t x = 0; x < stride; ++x) {
      const int a = x >= std::size_t(channels) ? row[x - channels] : 0;
      const int b = previous[x];
      const int c = x >= std::size_t(channels) ? previous[x - channels] : 0;
      int predictor = 0;
      switch (filter) {
        case 0: predictor = 0; break;
        case 1: predictor = a; break;
        case 2: predictor = b; break;
        case 3: predictor = (a + b) / 2; break;
        case 4: {
          const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
          predictor = pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
          break;
        }
        default: return fail("filter type " + std::to_string(filter));
      }
      row[x] = std::uint8_t(line[1 + x] + predictor);
    }
    for (std::uint32_t x = 0; x < out.width; ++x) {
      const std::uint8_t* p = row.data() + std::size_t(x) * channels;
      if (colour_type == 3) {
        if (p[0] >= palette.size()) return fail("palette index beyond PLTE");
        out.pixels.push_back(palette[p[0]]);
      } else if (channels <= 2) {
        out.pixels.push_back({p[0], p[0], p[0]});
      } else {
        out.pixels.push_back({p[0], p[1], p[2]});
      }
    }
    previous = row;
  }
  return out;
}

// A PNG that decodes whole and has something drawn on it: a background, a frame and a curve are
// at least three colours.
inline ::testing::AssertionResult is_png(const std::string& bytes) {
  const DecodedPng png = decode_png(bytes);
  if (!png.error.empty()) return ::testing::AssertionFailure() << png.error;
  std::set<Rgb> seen;
  for (const Rgb& p : png.pixels) {
    if (seen.insert(p).second && seen.size() >= 3) return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure() << "a blank image (" << seen.size() << " colours)";
}

// The width and height an SVG's root element declares (gnuplot: <svg width="800" height="560" ...>).
inline std::array<std::uint32_t, 2> svg_size(const std::string& svg) {
  const auto root = svg.find("<svg");
  const auto end = svg.find('>', root);
  if (root == std::string::npos || end == std::string::npos) return {0, 0};
  const std::string tag = svg.substr(root, end - root);
  const auto attribute = [&](const std::string& name) -> std::uint32_t {
    const auto at = tag.find(" " + name + "=\"");
    return at == std::string::npos
               ? 0
               : static_cast<std::uint32_t>(std::strtoul(tag.c_str() + at + name.size() + 3, nullptr, 10));
  };
  return {attribute("width"), attribute("height")};
}

// A PNG that decodes whole, has something drawn on it and is the size its SVG twin declares
// (both drawn by one gnuplot script, with one size).
inline ::testing::AssertionResult is_png_of_svg_size(const std::string& png, const std::string& svg) {
  if (::testing::AssertionResult drawn = is_png(png); !drawn) return drawn;
  const DecodedPng image = decode_png(png);
  const std::array<std::uint32_t, 2> size = svg_size(svg);
  if (size[0] == 0 || image.width != size[0] || image.height != size[1]) {
    return ::testing::AssertionFailure() << "the PNG is " << image.width << "x" << image.height << ", its SVG "
                                         << size[0] << "x" << size[1];
  }
  return ::testing::AssertionSuccess();
}

// "#RRGGBB" as a colour.
inline Rgb rgb(const std::string& hex) {
  const auto byte = [&hex](std::size_t at) { return std::uint8_t(std::stoi(hex.substr(at, 2), nullptr, 16)); };
  return {byte(1), byte(3), byte(5)};
}

// The pixels drawn in `colour`: the colour itself, or an anti-aliased blend of it with the white
// background that is at least half the colour (p = c + t (white − c) with t <= 1/2, to within
// a few levels), as cairo leaves them along a line's edges and wherever a line is thin.
inline std::size_t pixels_of_colour(const DecodedPng& png, const Rgb& colour) {
  double towards_white[3], length2 = 0.0;
  for (int c = 0; c < 3; ++c) {
    towards_white[c] = 255.0 - colour[c];
    length2 += towards_white[c] * towards_white[c];
  }
  std::size_t n = 0;
  for (const Rgb& p : png.pixels) {
    double t = 0.0;
    if (length2 > 0.0) {
      for (int c = 0; c < 3; ++c) t += (double(p[c]) - colour[c]) * towards_white[c];
      t /= length2;
    }
    if (t < -0.02 || t > 0.5) continue;
    double residual = 0.0;
    for (int c = 0; c < 3; ++c) {
      const double d = double(p[c]) - (colour[c] + std::max(t, 0.0) * towards_white[c]);
      residual += d * d;
    }
    n += residual <= 12.0 * 12.0 ? 1 : 0;
  }
  return n;
}

inline std::size_t distinct_colours(const DecodedPng& png) {
  std::set<Rgb> seen(png.pixels.begin(), png.pixels.end());
  return seen.size();
}

// A figure as the tests want it: a PNG that decodes, of the size its terminal was given, not
// blank (more than the background and the frame), with each of `colours` drawn in at least
// `min_pixels` pixels.
inline ::testing::AssertionResult is_figure(const std::string& path, std::uint32_t width, std::uint32_t height,
                                           const std::vector<std::string>& colours = {},
                                           std::size_t min_pixels = 20) {
  std::string bytes;
  {
    FILE* f = std::fopen(path.c_str(), "rb");
    if (f == nullptr) return ::testing::AssertionFailure() << path << ": cannot be opened";
    char buffer[65536];
    for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, f)) > 0;) bytes.append(buffer, n);
    std::fclose(f);
  }
  const DecodedPng png = decode_png(bytes);
  if (!png.error.empty()) return ::testing::AssertionFailure() << path << ": " << png.error;
  if (png.width != width || png.height != height) {
    return ::testing::AssertionFailure() << path << ": " << png.width << "x" << png.height << ", expected " << width
                                         << "x" << height;
  }
  if (distinct_colours(png) < 4) return ::testing::AssertionFailure() << path << ": blank (" << distinct_colours(png)
                                                                      << " colours)";
  for (const std::string& colour : colours) {
    const std::size_t n = pixels_of_colour(png, rgb(colour));
    if (n < min_pixels) {
      return ::testing::AssertionFailure() << path << ": " << colour << " in " << n << " pixels (at least "
                                           << min_pixels << " expected)";
    }
  }
  return ::testing::AssertionSuccess();
}

}  // namespace fopid::testing_support

#define SKIP_WITHOUT_GNUPLOT() \
  if (!::fopid::testing_support::have_gnuplot()) FOPID_SKIP_FOR_MISSING("gnuplot (Debian: gnuplot-nox)")
