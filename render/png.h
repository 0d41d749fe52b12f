#pragma once
// RGB PNG files through libpng: single frames of a run and figures' raster output. Writes are
// atomic (a temporary file in the same directory, renamed over the final name), so a crashed or
// interrupted run never leaves a truncated image under the final name.

#include <cstdint>
#include <string>
#include <vector>

#include "base/input_error.h"

namespace ltldmp::render {

struct Frame;

/// An 8-bit RGB image, rows top to bottom.
struct RgbImage {
  int width = 0;
  int height = 0;
  /// width * height * 3 bytes.
  std::vector<uint8_t> rgb;
};

/// Writes `rgb` (width * height * 3 bytes, rows top to bottom) to `path` as an 8-bit RGB PNG.
/// Throws base::InputError if the sizes do not match, std::runtime_error naming `path` if
/// the file cannot be written (missing directory, no permission, disk full).
void WritePng(const std::string& path, int width, int height, const std::vector<uint8_t>& rgb);

/// Writes the colour of a rendered frame.
void WritePng(const std::string& path, const Frame& frame);

/// Reads an 8-bit (or 16-bit, reduced) RGB or RGBA or grey PNG as RGB. Throws std::runtime_error
/// naming `path` if it cannot be opened or is not a PNG.
RgbImage ReadPng(const std::string& path);

}  // namespace ltldmp::render
