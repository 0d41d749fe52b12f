#include "render/png.h"

#include <png.h>

#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "base/atomic_file.h"
#include "base/input_error.h"
#include "render/renderer.h"

namespace ltldmp::render {
namespace {

// libpng reports errors by longjmp; the error text is kept here so that no C++ object with a
// destructor lives in the frames that the jump skips.
struct PngErrorState {
  char message[256] = {0};
};

void OnPngError(png_structp png, png_const_charp message) {
  auto* state = static_cast<PngErrorState*>(png_get_error_ptr(png));
  std::snprintf(state->message, sizeof(state->message), "%s", message);
  png_longjmp(png, 1);
}

void OnPngWarning(png_structp, png_const_charp) {}

// Returns nullptr on success, else libpng's message. Plain C style because of setjmp.
const char* EncodePng(FILE* file, int width, int height, const uint8_t* rgb, PngErrorState* state) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, state, OnPngError, OnPngWarning);
  if (png == nullptr) return "png_create_write_struct failed";
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_write_struct(&png, nullptr);
    return "png_create_info_struct failed";
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return state->message;
  }
  png_init_io(png, file);
  // Level 3 is ~3x faster than the default 6 and files are only slightly larger.
  png_set_compression_level(png, 3);
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8,
               PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int row = 0; row < height; ++row) {
    png_write_row(png, rgb + static_cast<size_t>(row) * static_cast<size_t>(width) * 3);
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return nullptr;
}

const char* DecodePng(FILE* file, int* width, int* height, uint8_t** rgb, PngErrorState* state) {
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, state, OnPngError, OnPngWarning);
  if (png == nullptr) return "png_create_read_struct failed";
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    return "png_create_info_struct failed";
  }
  *rgb = nullptr;
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    std::free(*rgb);
    *rgb = nullptr;
    return state->message;
  }
  png_init_io(png, file);
  png_read_info(png, info);
  png_set_strip_16(png);
  png_set_strip_alpha(png);
  png_set_palette_to_rgb(png);
  png_set_expand_gray_1_2_4_to_8(png);
  png_set_gray_to_rgb(png);
  png_read_update_info(png, info);
  *width = static_cast<int>(png_get_image_width(png, info));
  *height = static_cast<int>(png_get_image_height(png, info));
  const size_t stride = png_get_rowbytes(png, info);
  if (stride != static_cast<size_t>(*width) * 3) {
    png_destroy_read_struct(&png, &info, nullptr);
    return "unexpected row size after conversion to RGB";
  }
  *rgb = static_cast<uint8_t*>(std::malloc(stride * static_cast<size_t>(*height)));
  if (*rgb == nullptr) {
    png_destroy_read_struct(&png, &info, nullptr);
    return "out of memory";
  }
  for (int row = 0; row < *height; ++row) {
    png_read_row(png, *rgb + stride * static_cast<size_t>(row), nullptr);
  }
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return nullptr;
}

}  // namespace

void WritePng(const std::string& path, int width, int height, const std::vector<uint8_t>& rgb) {
  if (width < 1 || height < 1) {
    throw base::InputError("WritePng(" + path + "): expected a positive size, got " +
                           std::to_string(width) + "x" + std::to_string(height));
  }
  const size_t expected = static_cast<size_t>(width) * static_cast<size_t>(height) * 3;
  if (rgb.size() != expected) {
    throw base::InputError("WritePng(" + path + "): expected " + std::to_string(expected) +
                           " bytes for " + std::to_string(width) + "x" + std::to_string(height) +
                           " RGB, got " + std::to_string(rgb.size()));
  }
  // libpng streams into a FILE*, so it writes the temporary file of an AtomicFile, which is
  // renamed over `path` only once the whole image is on disk.
  const auto fail = [&path](const std::string& reason) {
    return std::runtime_error("WritePng: cannot write '" + path + "': " + reason);
  };
  try {
    base::AtomicFile target(path);
    FILE* file = std::fopen(target.temporary_path().c_str(), "wb");
    if (file == nullptr) {
      throw fail("opening '" + target.temporary_path().string() + "': " + std::strerror(errno));
    }
    PngErrorState state;
    const char* error = EncodePng(file, width, height, rgb.data(), &state);
    const bool flushed = std::fflush(file) == 0;
    const int flush_errno = errno;
    const bool closed = std::fclose(file) == 0;
    if (error != nullptr || !flushed || !closed) {
      throw fail(error != nullptr ? std::string(error) : std::string(std::strerror(flush_errno)));
    }
    target.Commit();
  } catch (const std::filesystem::filesystem_error& error) {
    throw fail(error.code().message() + " (" + error.path1().string() + ")");
  }
}

void WritePng(const std::string& path, const Frame& frame) {
  WritePng(path, frame.width, frame.height, frame.rgb);
}

RgbImage ReadPng(const std::string& path) {
  FILE* file = std::fopen(path.c_str(), "rb");
  if (file == nullptr) {
    throw std::runtime_error("ReadPng: cannot open '" + path + "': " + std::strerror(errno));
  }
  PngErrorState state;
  int width = 0;
  int height = 0;
  uint8_t* pixels = nullptr;
  const char* error = DecodePng(file, &width, &height, &pixels, &state);
  std::fclose(file);
  if (error != nullptr) {
    throw std::runtime_error("ReadPng: '" + path + "' is not a readable PNG: " + error);
  }
  RgbImage image;
  image.width = width;
  image.height = height;
  image.rgb.assign(pixels, pixels + static_cast<size_t>(width) * height * 3);
  std::free(pixels);
  return image;
}

}  // namespace ltldmp::render
