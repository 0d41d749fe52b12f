// Figure::Save: the file format from the extension, a cairo surface that streams into a
// base::AtomicFile's temporary file, and the commit that gives the file its name.

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <cairo.h>

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "base/atomic_file.h"
#include "base/input_error.h"
#include "render/figures/axes_impl.h"
#include "render/figures/figure_layout.h"
#include "render/figures/plot.h"

namespace ltldmp::figures {
namespace {

enum class Format { kPng, kSvg, kPdf };

std::string Lowercase(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// The format `path` asks for; throws base::InputError for another extension.
Format FormatOf(const std::string& path) {
  const std::size_t dot = path.find_last_of('.');
  const std::size_t slash = path.find_last_of('/');
  const std::string ext = (dot == std::string::npos || (slash != std::string::npos && dot < slash))
                              ? ""
                              : Lowercase(path.substr(dot));
  if (ext == ".png") return Format::kPng;
  if (ext == ".svg") return Format::kSvg;
  if (ext == ".pdf") return Format::kPdf;
  throw base::InputError("Figure::Save: '" + path + "' has extension '" + ext +
                         "'; expected .png, .svg or .pdf");
}

cairo_status_t WriteToFile(void* closure, const unsigned char* data, unsigned int length) {
  std::FILE* file = static_cast<std::FILE*>(closure);
  return std::fwrite(data, 1, length, file) == length ? CAIRO_STATUS_SUCCESS
                                                      : CAIRO_STATUS_WRITE_ERROR;
}

// The open stream and the cairo objects of one Save, released in reverse order on every path
// out (the temporary file itself belongs to the AtomicFile).
struct CairoOutput {
  std::FILE* file = nullptr;
  cairo_surface_t* surface = nullptr;
  cairo_t* cr = nullptr;
  ~CairoOutput() {
    if (cr) cairo_destroy(cr);
    if (surface) cairo_surface_destroy(surface);
    if (file) std::fclose(file);
  }
};

// Draws the figure into `temporary` in `format`. Throws std::runtime_error naming `path` (the
// file the caller will commit) if it cannot be written.
void WriteFigure(const std::string& path, const std::filesystem::path& temporary, Format format,
                 const FigureOptions& options, const std::string& title, int rows, int cols,
                 const std::vector<const Axes::Impl*>& panels) {
  CairoOutput out;
  out.file = std::fopen(temporary.c_str(), "wb");
  if (!out.file) {
    throw std::runtime_error("Figure::Save: cannot write '" + path +
                             "': cannot create the temporary file '" + temporary.string() +
                             "': " + std::strerror(errno));
  }
  const double W = options.width, H = options.height;
  switch (format) {
    case Format::kPng:
      out.surface = cairo_image_surface_create(
          CAIRO_FORMAT_ARGB32, static_cast<int>(std::lround(W * options.png_scale)),
          static_cast<int>(std::lround(H * options.png_scale)));
      break;
    case Format::kSvg:
      out.surface = cairo_svg_surface_create_for_stream(WriteToFile, out.file, W, H);
      break;
    case Format::kPdf:
      out.surface = cairo_pdf_surface_create_for_stream(WriteToFile, out.file, W, H);
      break;
  }
  auto check = [&](cairo_status_t status, const char* what) {
    if (status != CAIRO_STATUS_SUCCESS) {
      throw std::runtime_error("Figure::Save: cannot write '" + path + "': " + what + ": " +
                               cairo_status_to_string(status));
    }
  };
  check(cairo_surface_status(out.surface), "creating the cairo surface");
  out.cr = cairo_create(out.surface);
  check(cairo_status(out.cr), "creating the cairo context");
  if (format == Format::kPng) cairo_scale(out.cr, options.png_scale, options.png_scale);
  internal::DrawFigure(out.cr, options, title, rows, cols, panels);
  check(cairo_status(out.cr), "drawing");
  cairo_destroy(out.cr);
  out.cr = nullptr;
  if (format == Format::kPng) {
    cairo_surface_flush(out.surface);
    check(cairo_surface_write_to_png_stream(out.surface, WriteToFile, out.file),
          "encoding the PNG");
  } else {
    cairo_surface_finish(out.surface);
    check(cairo_surface_status(out.surface), "finishing the document");
  }
  cairo_surface_destroy(out.surface);
  out.surface = nullptr;
  const bool write_failed = std::fflush(out.file) != 0 || std::ferror(out.file);
  const int close_result = std::fclose(out.file);
  out.file = nullptr;
  if (write_failed || close_result != 0) {
    throw std::runtime_error("Figure::Save: cannot write '" + path + "': " + std::strerror(errno));
  }
}

}  // namespace

void Figure::Save(const std::string& path) const {
  const Format format = FormatOf(path);
  std::vector<const Axes::Impl*> panels;
  for (const auto& axes : axes_) panels.push_back(axes->impl_.get());
  try {
    base::AtomicFile file(path);
    WriteFigure(path, file.temporary_path(), format, options_, title_, rows_, cols_, panels);
    file.Commit();
  } catch (const std::filesystem::filesystem_error& e) {
    // Creating the folders or the final rename failed; the AtomicFile removed its temporary.
    throw std::runtime_error("Figure::Save: cannot write '" + path + "': " + e.what());
  }
}

}  // namespace ltldmp::figures
