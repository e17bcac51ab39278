#pragma once
// Shared by the tests of the figures (plots.hpp, study_figures.hpp, loop_figures.hpp): whether
// gnuplot is there, and what a figure must be: a PNG that decodes whole (every chunk's CRC, the
// image data inflated to exactly its scanlines, each filter known), of the size its SVG twin
// declares, with something drawn on it.
#include <gtest/gtest.h>
#include <zlib.h>

#include <array>
#include <cstdint>
#include <cstdlib>
#include <set>
#include <stdexcept>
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

// A decoded PNG: its size and how many distinct pixel values it has (1: a blank image).
struct PngImage {
  std::uint32_t width = 0, height = 0;
  std::size_t distinct_pixels = 0;
};

namespace png_detail {

inline std::uint32_t big_endian(const std::string& bytes, std::size_t at) {
  return static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[at])) << 24 |
         static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[at + 1])) << 16 |
         static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[at + 2])) << 8 |
         static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[at + 3]));
}

inline int paeth(int a, int b, int c) {
  const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
  return pa <= pb && pa <= pc ? a : (pb <= pc ? b : c);
}

}  // namespace png_detail

// Decodes `bytes` as a non-interlaced PNG of 8-bit samples (what gnuplot's png terminals write);
// throws std::runtime_error saying what is wrong.
inline PngImage decode_png(const std::string& bytes) {
  using png_detail::big_endian;
  static const std::string magic = "\x89PNG\r\n\x1a\n";
  if (bytes.compare(0, magic.size(), magic) != 0) throw std::runtime_error("no PNG signature");
  PngImage image;
  int colour_type = -1, channels = 0;
  bool ended = false;
  std::string data;  // the IDAT chunks' bytes, joined
  for (std::size_t at = magic.size(); !ended;) {
    if (at + 12 > bytes.size()) throw std::runtime_error("truncated before IEND");
    const std::uint32_t length = big_endian(bytes, at);
    const std::string type = bytes.substr(at + 4, 4);
    if (length > bytes.size() - at - 12) throw std::runtime_error("chunk " + type + " runs past the end");
    const auto* chunk = reinterpret_cast<const Bytef*>(bytes.data() + at + 4);
    if (crc32(0, chunk, 4 + length) != big_endian(bytes, at + 8 + length)) {
      throw std::runtime_error("chunk " + type + ": wrong CRC");
    }
    const std::string body = bytes.substr(at + 8, length);
    if (type == "IHDR") {
      if (length != 13) throw std::runtime_error("IHDR of " + std::to_string(length) + " bytes");
      image.width = big_endian(body, 0);
      image.height = big_endian(body, 4);
      colour_type = static_cast<unsigned char>(body[9]);
      const std::array<int, 7> per_type = {1, 0, 3, 1, 2, 0, 4};  // samples a pixel, by colour type
      if (static_cast<unsigned char>(body[8]) != 8 || colour_type > 6 || per_type[colour_type] == 0 ||
          body[12] != 0) {
        throw std::runtime_error("not an 8-bit, non-interlaced image");
      }
      channels = per_type[colour_type];
    } else if (type == "IDAT") {
      data += body;
    } else if (type == "IEND") {
      ended = true;
    }
    at += 12 + length;
  }
  if (channels == 0) throw std::runtime_error("no IHDR");
  if (image.width == 0 || image.height == 0) throw std::runtime_error("an empty image");
  const std::size_t stride = static_cast<std::size_t>(image.width) * static_cast<std::size_t>(channels);
  std::vector<unsigned char> raw(image.height * (stride + 1) + 1);  // one byte more: exactly this size
  uLongf size = static_cast<uLongf>(raw.size());
  if (uncompress(raw.data(), &size, reinterpret_cast<const Bytef*>(data.data()), static_cast<uLong>(data.size())) !=
          Z_OK ||
      size != raw.size() - 1) {
    throw std::runtime_error("the image data do not inflate to " + std::to_string(image.height) + " scanlines");
  }
  // Undo each scanline's filter (PNG specification, section 9) and collect the pixel values.
  std::vector<unsigned char> previous(stride, 0), line(stride);
  std::set<std::vector<unsigned char>> seen;
  for (std::uint32_t y = 0; y < image.height; ++y) {
    const unsigned char* row = raw.data() + y * (stride + 1);
    const int filter = row[0];
    if (filter > 4) throw std::runtime_error("scanline " + std::to_string(y) + ": unknown filter");
    for (std::size_t i = 0; i < stride; ++i) {
      const int a = i >= static_cast<std::size_t>(channels) ? line[i - channels] : 0, b = previous[i];
      const int c = i >= static_cast<std::size_t>(channels) ? previous[i - channels] : 0;
      const int predictor = filter == 0 ? 0 : filter == 1 ? a : filter == 2 ? b : filter == 3 ? (a + b) / 2
                                                                                              : png_detail::paeth(a, b, c);
      line[i] = static_cast<unsigned char>(row[1 + i] + predictor);
    }
    for (std::size_t x = 0; x < stride && seen.size() < 64; x += channels) {
      seen.insert(std::vector<unsigned char>(line.begin() + x, line.begin() + x + channels));
    }
    previous = line;
  }
  image.distinct_pixels = seen.size();
  return image;
}

// A PNG that decodes whole and has something drawn on it (a background, axes and a curve are at
// least three colours).
inline ::testing::AssertionResult is_png(const std::string& bytes) {
  try {
    const PngImage image = decode_png(bytes);
    if (image.distinct_pixels < 3) {
      return ::testing::AssertionFailure() << "a blank image (" << image.distinct_pixels << " colours)";
    }
    return ::testing::AssertionSuccess();
  } catch (const std::exception& e) {
    return ::testing::AssertionFailure() << e.what();
  }
}

// The width and height an SVG's root element declares (gnuplot: <svg width="800" height="560" ...>).
inline std::array<std::uint32_t, 2> svg_size(const std::string& svg) {
  const auto root = svg.find("<svg");
  const auto end = svg.find('>', root);
  if (root == std::string::npos || end == std::string::npos) return {0, 0};
  const std::string tag = svg.substr(root, end - root);
  const auto attribute = [&](const std::string& name) -> std::uint32_t {
    const auto at = tag.find(" " + name + "=\"");
    return at == std::string::npos ? 0 : static_cast<std::uint32_t>(std::strtoul(tag.c_str() + at + name.size() + 3, nullptr, 10));
  };
  return {attribute("width"), attribute("height")};
}

// A PNG that decodes whole, has something drawn on it and is the size its SVG twin declares.
inline ::testing::AssertionResult is_png_of_svg_size(const std::string& png, const std::string& svg) {
  if (::testing::AssertionResult drawn = is_png(png); !drawn) return drawn;
  const PngImage image = decode_png(png);
  const std::array<std::uint32_t, 2> size = svg_size(svg);
  if (size[0] == 0 || image.width != size[0] || image.height != size[1]) {
    return ::testing::AssertionFailure() << "the PNG is " << image.width << "x" << image.height << ", its SVG "
                                         << size[0] << "x" << size[1];
  }
  return ::testing::AssertionSuccess();
}

}  // namespace fopid::testing_support

#define SKIP_WITHOUT_GNUPLOT() \
  if (!::fopid::testing_support::have_gnuplot()) FOPID_SKIP_FOR_MISSING("gnuplot (Debian: gnuplot-nox)")
