#include "render/perception.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "base/input_error.h"
#include "render/renderer.h"

namespace ltldmp::render {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Focal length in pixels of MuJoCo's perspective projection: fovy spans the image height, and
// pixels are square.
double FocalPixels(const CameraPose& camera, int height) {
  return 0.5 * height / std::tan(0.5 * camera.fovy_deg * kPi / 180.0);
}

void Require(bool ok, const std::string& field, const std::string& expected, double got) {
  if (!ok) {
    throw base::InputError(field + ": expected " + expected + ", got " + std::to_string(got));
  }
}

void ToHsv(uint8_t r8, uint8_t g8, uint8_t b8, double* hue_deg, double* saturation, double* value) {
  const double r = r8 / 255.0;
  const double g = g8 / 255.0;
  const double b = b8 / 255.0;
  const double max = std::max({r, g, b});
  const double min = std::min({r, g, b});
  const double chroma = max - min;
  *value = max;
  *saturation = max > 0.0 ? chroma / max : 0.0;
  double h = 0.0;
  if (chroma > 0.0) {
    if (max == r) {
      h = std::fmod((g - b) / chroma, 6.0);
    } else if (max == g) {
      h = (b - r) / chroma + 2.0;
    } else {
      h = (r - g) / chroma + 4.0;
    }
  }
  h *= 60.0;
  if (h < 0.0) h += 360.0;
  *hue_deg = h;
}

}  // namespace

bool MatchesColor(const ColorSegmentation& color, const uint8_t* px) {
  if (color.space == ColorSegmentation::Space::kRgb) {
    for (int c = 0; c < 3; ++c) {
      if (std::abs(static_cast<int>(px[c]) - static_cast<int>(color.rgb[c])) >
          color.rgb_tolerance) {
        return false;
      }
    }
    return true;
  }
  double hue, saturation, value;
  ToHsv(px[0], px[1], px[2], &hue, &saturation, &value);
  if (saturation < color.min_saturation || value < color.min_value) return false;
  double difference = std::fabs(hue - color.hue_deg);
  difference = std::min(difference, 360.0 - difference);
  return difference <= color.hue_tolerance_deg;
}

void ColorSegmentation::Validate() const {
  Require(rgb_tolerance >= 0 && rgb_tolerance <= 255, "ColorSegmentation.rgb_tolerance",
          "a value in [0, 255]", rgb_tolerance);
  Require(hue_deg >= 0.0 && hue_deg < 360.0, "ColorSegmentation.hue_deg", "degrees in [0, 360)",
          hue_deg);
  Require(hue_tolerance_deg >= 0.0 && hue_tolerance_deg <= 180.0,
          "ColorSegmentation.hue_tolerance_deg", "degrees in [0, 180]", hue_tolerance_deg);
  Require(min_saturation >= 0.0 && min_saturation <= 1.0, "ColorSegmentation.min_saturation",
          "a value in [0, 1]", min_saturation);
  Require(min_value >= 0.0 && min_value <= 1.0, "ColorSegmentation.min_value", "a value in [0, 1]",
          min_value);
}

void LocateOptions::Validate() const {
  color.Validate();
  Require(max_depth_m > 0.0, "LocateOptions.max_depth_m", "a positive distance in metres",
          max_depth_m);
  Require(min_pixels >= 1, "LocateOptions.min_pixels", ">= 1", min_pixels);
  for (int i = 0; i < 3; ++i) {
    Require(box_half_extents_m[i] >= 0.0 && std::isfinite(box_half_extents_m[i]),
            "LocateOptions.box_half_extents_m[" + std::to_string(i) + "]",
            "a half extent >= 0 in metres", box_half_extents_m[i]);
  }
  Require(sphere_radius_m >= 0.0 && std::isfinite(sphere_radius_m), "LocateOptions.sphere_radius_m",
          "a radius >= 0 in metres", sphere_radius_m);
}

CameraPose GetCameraPose(const mjModel& model, const mjData& data, const std::string& name) {
  const int id = FindCamera(model, name);
  CameraPose pose;
  for (int i = 0; i < 3; ++i) {
    pose.position[i] = data.cam_xpos[3 * id + i];
    for (int j = 0; j < 3; ++j) pose.rotation(i, j) = data.cam_xmat[9 * id + 3 * i + j];
  }
  pose.fovy_deg = model.cam_fovy[id];
  return pose;
}

Projection ProjectPoint(const CameraPose& camera, int width, int height,
                        const Eigen::Vector3d& point_world) {
  const Eigen::Vector3d p = camera.rotation.transpose() * (point_world - camera.position);
  const double f = FocalPixels(camera, height);
  Projection projection;
  projection.depth_m = -p.z();
  projection.column = 0.5 * width + f * p.x() / projection.depth_m;
  projection.row = 0.5 * height - f * p.y() / projection.depth_m;
  return projection;
}

Eigen::Vector3d BackProject(const CameraPose& camera, int width, int height, double column,
                            double row, double depth_m) {
  const double f = FocalPixels(camera, height);
  const Eigen::Vector3d p((column - 0.5 * width) * depth_m / f, (0.5 * height - row) * depth_m / f,
                          -depth_m);
  return camera.position + camera.rotation * p;
}

Detection LocateByColor(const Frame& frame, const CameraPose& camera,
                        const LocateOptions& options) {
  options.Validate();
  const size_t pixels = static_cast<size_t>(std::max(frame.width, 0)) *
                        static_cast<size_t>(std::max(frame.height, 0));
  if (pixels == 0 || frame.rgb.size() != 3 * pixels) {
    throw base::InputError(
        "LocateByColor: expected a frame with width * height * 3 RGB "
        "bytes, got " +
        std::to_string(frame.width) + "x" + std::to_string(frame.height) + " with " +
        std::to_string(frame.rgb.size()) + " bytes");
  }
  if (frame.depth_m.size() != pixels) {
    throw base::InputError(
        "LocateByColor: expected a frame with depth (width * height = " + std::to_string(pixels) +
        " values; render with "
        "RenderOptions.depth = true), got " +
        std::to_string(frame.depth_m.size()));
  }
  std::vector<uint8_t> mask(pixels, 0);
  int colour_matches = 0;
  for (size_t k = 0; k < pixels; ++k) {
    mask[k] = MatchesColor(options.color, &frame.rgb[3 * k]) ? 1 : 0;
    colour_matches += mask[k];
  }
  const int w = frame.width;
  const int h = frame.height;
  auto kept = [&](int row, int col) {
    const size_t k = static_cast<size_t>(row) * w + col;
    if (!mask[k]) return false;
    if (!options.erode) return true;
    return row > 0 && row + 1 < h && col > 0 && col + 1 < w && mask[k - 1] && mask[k + 1] &&
           mask[k - w] && mask[k + w];
  };
  Detection detection;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Vector3d low = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d high = -low;
  for (int row = 0; row < h; ++row) {
    for (int col = 0; col < w; ++col) {
      if (!kept(row, col)) continue;
      const double depth = frame.depth_m[static_cast<size_t>(row) * w + col];
      if (!(depth > 0.0) || depth >= options.max_depth_m) continue;
      const Eigen::Vector3d point = BackProject(camera, w, h, col + 0.5, row + 0.5, depth);
      sum += point;
      low = low.cwiseMin(point);
      high = high.cwiseMax(point);
      ++detection.pixel_count;
    }
  }
  if (detection.pixel_count < options.min_pixels) {
    detection.reason = "only " + std::to_string(detection.pixel_count) +
                       " pixels of the target colour with depth below " +
                       std::to_string(options.max_depth_m) + " m (" +
                       std::to_string(colour_matches) + " of the colour at any depth, before " +
                       "erosion), expected at least " + std::to_string(options.min_pixels);
    return detection;
  }
  detection.found = true;
  detection.surface_centroid = sum / detection.pixel_count;
  if (options.box_half_extents_m.maxCoeff() > 0.0) {
    for (int i = 0; i < 3; ++i) {
      const double half = options.box_half_extents_m[i];
      if (high[i] - low[i] >= 1.5 * half) {
        detection.position[i] = 0.5 * (low[i] + high[i]);
      } else if (camera.position[i] > detection.surface_centroid[i]) {
        detection.position[i] = high[i] - half;
      } else {
        detection.position[i] = low[i] + half;
      }
    }
  } else {
    const Eigen::Vector3d ray = detection.surface_centroid - camera.position;
    detection.position =
        detection.surface_centroid + (2.0 / 3.0) * options.sphere_radius_m * ray.normalized();
  }
  return detection;
}

}  // namespace ltldmp::render
