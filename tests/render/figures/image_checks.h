#pragma once
// Helpers shared by the figure tests: a small test figure, reading a PNG back through cairo,
// counting pixels near a colour inside a region, and a small XML well-formedness check for the
// SVG output (no XML library is a dependency of ltldmp). Scratch folders and exception messages:
// tests/support/.

#include <cairo.h>
#include <gtest/gtest.h>

#include <cctype>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "render/figures/plot.h"

namespace ltldmp::figures::testing {

/// Saves to `path` a figure with one blue (colors::kLearned) diagonal from the lower-left to
/// the upper-right corner of its axes, ranges [0, 1] x [0, 1].
inline void DiagonalFigure(const std::string& path, const FigureOptions& options = {}) {
  Figure figure(1, 1, options);
  Axes& ax = figure.At(0, 0);
  ax.SetXRange(0, 1);
  ax.SetYRange(0, 1);
  ax.AddLine(std::vector<double>{0, 1}, std::vector<double>{0, 1},
             {colors::kLearned, 2.0, Dash::kSolid}, "diagonal");
  figure.Save(path);
}

/// An 8-bit RGB image read back from a PNG (alpha dropped; our figures are opaque).
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  // row-major, 3 bytes per pixel
  bool ok = false;
  std::string error;
};

inline Image ReadPng(const std::string& path) {
  Image image;
  cairo_surface_t* s = cairo_image_surface_create_from_png(path.c_str());
  if (cairo_surface_status(s) != CAIRO_STATUS_SUCCESS) {
    image.error = cairo_status_to_string(cairo_surface_status(s));
    cairo_surface_destroy(s);
    return image;
  }
  cairo_surface_flush(s);
  image.width = cairo_image_surface_get_width(s);
  image.height = cairo_image_surface_get_height(s);
  const int stride = cairo_image_surface_get_stride(s);
  const unsigned char* data = cairo_image_surface_get_data(s);
  const cairo_format_t format = cairo_image_surface_get_format(s);
  image.rgb.resize(static_cast<std::size_t>(image.width) * image.height * 3);
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      std::uint8_t* out = &image.rgb[(static_cast<std::size_t>(y) * image.width + x) * 3];
      if (format == CAIRO_FORMAT_ARGB32 || format == CAIRO_FORMAT_RGB24) {
        std::uint32_t p;
        std::memcpy(&p, data + y * stride + 4 * x, 4);
        out[0] = (p >> 16) & 0xff;
        out[1] = (p >> 8) & 0xff;
        out[2] = p & 0xff;
      } else {
        out[0] = out[1] = out[2] = 0;
      }
    }
  }
  image.ok = true;
  cairo_surface_destroy(s);
  return image;
}

/// A region of an image as fractions of its size: [x0, x1) x [y0, y1), y down.
struct Region {
  double x0 = 0, y0 = 0, x1 = 1, y1 = 1;
};

/// Pixels in `region` whose every channel is within `tolerance` (0..255) of `color`.
inline int CountNear(const Image& image, const Color& color, int tolerance = 30,
                     Region region = {}) {
  const int r = static_cast<int>(color.r * 255 + 0.5), g = static_cast<int>(color.g * 255 + 0.5),
            b = static_cast<int>(color.b * 255 + 0.5);
  const int xa = static_cast<int>(region.x0 * image.width),
            xb = static_cast<int>(region.x1 * image.width);
  const int ya = static_cast<int>(region.y0 * image.height),
            yb = static_cast<int>(region.y1 * image.height);
  int n = 0;
  for (int y = ya; y < yb; ++y) {
    for (int x = xa; x < xb; ++x) {
      const std::uint8_t* p = &image.rgb[(static_cast<std::size_t>(y) * image.width + x) * 3];
      if (std::abs(p[0] - r) <= tolerance && std::abs(p[1] - g) <= tolerance &&
          std::abs(p[2] - b) <= tolerance) {
        ++n;
      }
    }
  }
  return n;
}

/// The colour a translucent `color` makes over white.
inline Color OverWhite(const Color& color) {
  return {1 - color.a + color.a * color.r, 1 - color.a + color.a * color.g,
          1 - color.a + color.a * color.b, 1.0};
}

inline std::string ReadFileText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline int CountOccurrences(const std::string& text, const std::string& needle) {
  int n = 0;
  for (std::size_t pos = text.find(needle); pos != std::string::npos;
       pos = text.find(needle, pos + needle.size())) {
    ++n;
  }
  return n;
}

/// The <path> elements cairo's SVG output draws: those after its <defs> (which hold glyph
/// outlines and one clip path per clipped drawing operation).
inline int CountDrawnPaths(const std::string& svg) {
  const std::size_t defs_end = svg.rfind("</defs>");
  return CountOccurrences(defs_end == std::string::npos ? svg : svg.substr(defs_end), "<path");
}

/// True if `xml` is well formed as far as tags go: every element closed in order, attributes
/// quoted, one root; comments, processing instructions, DOCTYPE and CDATA skipped. On failure
/// *error says where.
inline bool IsWellFormedXml(const std::string& xml, std::string* error) {
  std::vector<std::string> stack;
  int roots = 0;
  std::size_t i = 0;
  auto fail = [&](const std::string& what) {
    *error = what + " at offset " + std::to_string(i);
    return false;
  };
  auto name_char = [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == ':' || c == '-' || c == '_' ||
           c == '.';
  };
  while (i < xml.size()) {
    if (xml[i] != '<') {
      if (stack.empty() && !std::isspace(static_cast<unsigned char>(xml[i]))) {
        return fail("text outside the root element");
      }
      ++i;
      continue;
    }
    auto skip_to = [&](const std::string& end) {
      const std::size_t e = xml.find(end, i);
      if (e == std::string::npos) return false;
      i = e + end.size();
      return true;
    };
    if (xml.compare(i, 4, "<!--") == 0) {
      if (!skip_to("-->")) return fail("unterminated comment");
      continue;
    }
    if (xml.compare(i, 9, "<![CDATA[") == 0) {
      if (!skip_to("]]>")) return fail("unterminated CDATA");
      continue;
    }
    if (xml.compare(i, 2, "<?") == 0) {
      if (!skip_to("?>")) return fail("unterminated processing instruction");
      continue;
    }
    if (xml.compare(i, 2, "<!") == 0) {
      if (!skip_to(">")) return fail("unterminated declaration");
      continue;
    }
    const bool closing = xml.compare(i, 2, "</") == 0;
    i += closing ? 2 : 1;
    const std::size_t start = i;
    while (i < xml.size() && name_char(xml[i])) ++i;
    const std::string name = xml.substr(start, i - start);
    if (name.empty()) return fail("element without a name");
    if (closing) {
      while (i < xml.size() && std::isspace(static_cast<unsigned char>(xml[i]))) ++i;
      if (i >= xml.size() || xml[i] != '>') return fail("bad closing tag </" + name);
      ++i;
      if (stack.empty() || stack.back() != name) return fail("mismatched </" + name + ">");
      stack.pop_back();
      continue;
    }
    // Attributes: name="value" or name='value'.
    bool self_closing = false;
    while (true) {
      while (i < xml.size() && std::isspace(static_cast<unsigned char>(xml[i]))) ++i;
      if (i >= xml.size()) return fail("unterminated tag <" + name);
      if (xml[i] == '>') {
        ++i;
        break;
      }
      if (xml.compare(i, 2, "/>") == 0) {
        i += 2;
        self_closing = true;
        break;
      }
      const std::size_t a = i;
      while (i < xml.size() && name_char(xml[i])) ++i;
      if (i == a) return fail("bad attribute in <" + name);
      while (i < xml.size() && std::isspace(static_cast<unsigned char>(xml[i]))) ++i;
      if (i >= xml.size() || xml[i] != '=') return fail("attribute without '=' in <" + name);
      ++i;
      while (i < xml.size() && std::isspace(static_cast<unsigned char>(xml[i]))) ++i;
      if (i >= xml.size() || (xml[i] != '"' && xml[i] != '\'')) {
        return fail("unquoted attribute in <" + name);
      }
      const char quote = xml[i++];
      const std::size_t e = xml.find(quote, i);
      if (e == std::string::npos) return fail("unterminated attribute in <" + name);
      if (xml.substr(i, e - i).find('<') != std::string::npos) return fail("'<' in an attribute");
      i = e + 1;
    }
    if (stack.empty()) ++roots;
    if (!self_closing) stack.push_back(name);
  }
  if (!stack.empty()) {
    *error = "unclosed <" + stack.back() + ">";
    return false;
  }
  if (roots != 1) {
    *error = std::to_string(roots) + " root elements; expected 1";
    return false;
  }
  return true;
}

}  // namespace ltldmp::figures::testing
