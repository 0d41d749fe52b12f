#pragma once
// Object positions from a rendered RGB-D frame, as the paper obtained them from the PR-2's
// head camera: pixels of the object's colour are segmented, their depths back-projected through
// the camera's pinhole intrinsics (from the model's fovy and the image size) and pose (from the
// simulation state), and averaged in the world frame. The average of the visible surface lies in
// front of the object's centre; a known object size (sphere radius or box half extents) corrects
// it.

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>

#include "base/input_error.h"

namespace ltldmp::render {

struct Frame;

/// Pose and field of view of a MuJoCo camera. MuJoCo cameras look along their -z axis with +y
/// up in the image and +x to the right.
struct CameraPose {
  /// Camera position in the world frame (metres): mjData::cam_xpos.
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  /// Columns are the camera's x, y, z axes in the world frame: mjData::cam_xmat.
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  /// Vertical field of view in degrees: mjModel::cam_fovy.
  double fovy_deg = 45.0;
};

/// The pose of camera `name` in the state `data` (positions must be current). Throws
/// base::InputError for an unknown camera (the message lists the model's cameras).
CameraPose GetCameraPose(const mjModel& model, const mjData& data, const std::string& name);

/// Pixel (column, row; rows top to bottom, pixel centres at +0.5) where a world point appears in
/// a width x height image of `camera`, and the point's depth along the optical axis (metres,
/// negative if behind the camera).
struct Projection {
  double column = 0.0;
  double row = 0.0;
  double depth_m = 0.0;
};
Projection ProjectPoint(const CameraPose& camera, int width, int height,
                        const Eigen::Vector3d& point_world);

/// World point seen at pixel (column, row) (pixel centres at +0.5) at `depth_m` along the
/// optical axis.
Eigen::Vector3d BackProject(const CameraPose& camera, int width, int height, double column,
                            double row, double depth_m);

/// Which pixels belong to the object.
struct ColorSegmentation {
  enum class Space { kRgb, kHsv };
  Space space = Space::kHsv;
  /// kRgb: a pixel matches if every channel is within rgb_tolerance of `rgb`.
  std::array<uint8_t, 3> rgb = {255, 0, 0};
  int rgb_tolerance = 60;
  /// kHsv: hue within hue_tolerance_deg of hue_deg (in [0, 360), wrapping), and saturation and
  /// value (each in [0, 1]) at least the minima, which keeps grey and dark pixels out whatever
  /// the lighting.
  double hue_deg = 0.0;
  double hue_tolerance_deg = 15.0;
  double min_saturation = 0.4;
  double min_value = 0.2;

  /// Throws base::InputError naming the bad field.
  void Validate() const;
};

struct LocateOptions {
  ColorSegmentation color;
  /// Pixels at or beyond this depth are background (e.g. the far plane); metres.
  double max_depth_m = 1e3;
  /// Fewer matching pixels than this is "not found".
  int min_pixels = 20;
  /// Drop matching pixels that have a non-matching 4-neighbour: edge pixels mix the object's
  /// colour with the background's, and their depth often belongs to the background.
  bool erode = true;
  /// Size correction for a sphere of this radius (metres; 0: none): the visible cap's pixels
  /// average to a point 2/3 of the radius in front of the centre (seen from afar), so the
  /// centroid is moved back by that along the viewing ray.
  double sphere_radius_m = 0.0;
  /// Size correction for a box aligned with the world axes (a cube on a table): its half
  /// extents in metres. When non-zero it replaces sphere_radius_m: along each world axis the
  /// centre is the middle of the visible points if they span at least 3/4 of the box, else the
  /// visible extreme nearest the camera moved back by the half extent.
  Eigen::Vector3d box_half_extents_m = Eigen::Vector3d::Zero();

  /// Throws base::InputError naming the bad field.
  void Validate() const;
};

/// The result of locating an object; `found` false comes with a reason.
struct Detection {
  bool found = false;
  std::string reason;
  /// Estimated centre (world frame, metres): surface_centroid with the size correction of
  /// LocateOptions applied (equal to surface_centroid without one).
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  /// Mean of the back-projected matching pixels (world frame, metres).
  Eigen::Vector3d surface_centroid = Eigen::Vector3d::Zero();
  int pixel_count = 0;
};

/// Whether one RGB pixel (3 bytes) matches `color` (RGB tolerance or HSV hue window with
/// minimum saturation and value).
bool MatchesColor(const ColorSegmentation& color, const uint8_t* rgb);

/// Locates the object of the given colour in `frame` (colour and depth, e.g. from Renderer) seen
/// from `camera`. Throws base::InputError for bad options or a frame without depth or with
/// inconsistent sizes; an object that is not visible is a Detection with found == false.
Detection LocateByColor(const Frame& frame, const CameraPose& camera, const LocateOptions& options);

}  // namespace ltldmp::render
