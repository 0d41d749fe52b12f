#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

#include "base/input_error.h"
#include "render/figures/checks.h"
#include "render/figures/plot.h"

namespace ltldmp::figures {

using internal::NumberText;

void FigureOptions::Validate() const {
  auto positive = [](const char* field, double v, double max) {
    if (!std::isfinite(v) || !(v > 0.0) || v > max) {
      throw base::InputError(std::string("FigureOptions.") + field + " is " + NumberText(v) +
                             "; expected a value in (0, " + NumberText(max) + "]");
    }
  };
  positive("width", width, 10000.0);
  positive("height", height, 10000.0);
  positive("png_scale", png_scale, 8.0);
  positive("font_size", font_size, 100.0);
  if (!std::isfinite(margin) || margin < 0.0 || 2 * margin >= std::min(width, height)) {
    throw base::InputError("FigureOptions.margin is " + NumberText(margin) +
                           "; expected >= 0 and less than half the width and height");
  }
}

Figure::Figure(int rows, int cols, const FigureOptions& options)
    : rows_(rows), cols_(cols), options_(options) {
  if (rows < 1 || rows > 16 || cols < 1 || cols > 16) {
    throw base::InputError("Figure: grid is " + std::to_string(rows) + " x " +
                           std::to_string(cols) + "; expected 1..16 rows and columns");
  }
  options_.Validate();
  for (int i = 0; i < rows * cols; ++i) axes_.push_back(std::make_unique<Axes>());
}

Figure::~Figure() = default;

Axes& Figure::At(int row, int col) {
  if (row < 0 || row >= rows_ || col < 0 || col >= cols_) {
    throw std::out_of_range("Figure::At: (" + std::to_string(row) + ", " + std::to_string(col) +
                            ") is outside the " + std::to_string(rows_) + " x " +
                            std::to_string(cols_) + " grid");
  }
  return *axes_[row * cols_ + col];
}

void Figure::SetTitle(const std::string& title) { title_ = title; }

}  // namespace ltldmp::figures
