#pragma once
// The network's object inputs measured from the PR-2's head camera, as the paper obtained them
// from the robot's RGB-D camera: the scene's initial state is rendered (colour and metric depth)
// from `head_camera`, each task object is segmented by its colour (pour: the container; reach:
// the bowl, the green cube, the red cube), its pixels are back-projected through the camera's
// pinhole intrinsics and pose into the world, and the object's known size and shape turn the
// visible surface into the point SceneObjects (robot_run.h) reports: the container frame (centre
// of the bottom's top face) or the centre of a cube or of the bowl, in the torso frame.
//
// Depth: MuJoCo writes no depth for translucent geoms (the container has alpha 0.7, the bowl
// 0.8: their pixels would carry the floor's or table's depth), whereas a real RGB-D sensor
// returns the surface of such an object. The frame (colour and depth) is therefore rendered
// from a copy of the model in which the task objects' geoms are opaque; nothing else changes.
//
// Shape model (every object stands upright and axis-aligned in the torso frame, which is not
// rotated): z is the highest visible point (a cube's or the bowl's top face, the container's
// rim) lowered by the known height above the reported point. For the cubes and the bowl, x and
// y are the middle of the visible extremes along each axis (the top face spans the full
// footprint; erosion pulls both extremes in by about a pixel, so the middle stays unbiased).
// The container is partly outside the image (with the default head pan it sits at the right
// border) and partly behind the right gripper's fingers, so its x, y come from a fit of a
// square rim (known wall spacing; the footprint must be square, as the default 0.22 x 0.22 m)
// to the visible rim points: each point belongs to the nearest wall and says where the centre
// lies along that wall's normal; walls not seen say nothing.
//
// Missing objects: an object whose colour is not seen (fewer than min_pixels matching pixels)
// is not an exception. Its ObjectEstimate has found == false and a reason naming the object,
// its entry in `objects` is NaN, CameraInputs::failure names every missing object, and
// max_error_m is +infinity. The caller decides: RequireAllFound() throws std::runtime_error
// with that message.

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "base/input_error.h"
#include "render/perception.h"
#include "render/renderer.h"
#include "sim/tasks/scene.h"

namespace ltldmp::experiments::robot {

/// An HSV colour target (hue in degrees, saturation and value minima in [0, 1]).
inline render::ColorSegmentation HsvTarget(double hue_deg, double hue_tolerance_deg,
                                           double min_saturation, double min_value) {
  render::ColorSegmentation color;
  color.space = render::ColorSegmentation::Space::kHsv;
  color.hue_deg = hue_deg;
  color.hue_tolerance_deg = hue_tolerance_deg;
  color.min_saturation = min_saturation;
  color.min_value = min_value;
  return color;
}

struct CameraInputsOptions {
  /// Camera to render from; it must exist in the scene's model (only the PR-2 carrier has the
  /// head camera).
  std::string camera = "head_camera";
  /// Image size in pixels; at most the scenes' offscreen buffer (640 x 480).
  int width = 640;
  int height = 480;
  // Colour targets from the rgba of sim/tasks/scene.cc. Hues: container (0.3 0.5 0.8) 216,
  // bowl (0.5 0.2 0.7) 276, red cube (0.85 0.1 0.1) 0, green cube (0.1 0.7 0.2) 130. The
  // saturation minima keep the PR-2's own red and green parts out (right palm and upper arm
  // 0.7 0.2 0.2: saturation 0.71; left ones 0.3 0.6 0.3: saturation 0.5, hue 120); the
  // container's and bowl's minima are lower, for shading.
  render::ColorSegmentation container = HsvTarget(216.0, 14.0, 0.3, 0.15);
  render::ColorSegmentation bowl = HsvTarget(280.0, 16.0, 0.35, 0.1);
  render::ColorSegmentation red_cube = HsvTarget(0.0, 10.0, 0.8, 0.1);
  render::ColorSegmentation green_cube = HsvTarget(130.0, 8.0, 0.75, 0.1);
  /// Fewer matching pixels (after erosion and component selection) means "not found".
  int min_pixels = 20;
  /// Drop matching pixels with a non-matching 4-neighbour (edge pixels mix colours and depths).
  bool erode = true;
  /// 4-connected components of the mask smaller than this fraction of the largest one are
  /// dropped (stray pixels of other things that happen to match), in (0, 1].
  double component_fraction = 0.2;
  /// Keep the rendered frame in CameraInputs::frame (for figures and debugging; 1.2 MB of
  /// colour plus 1.2 MB of depth at 640 x 480).
  bool keep_frame = false;

  /// Throws base::InputError naming the bad field, e.g.
  /// "CameraInputsOptions.width: expected >= 1, got 0".
  void Validate() const;
};

/// One object's measurement.
struct ObjectEstimate {
  std::string name;  // as in SceneObjects: container / bowl / green / red
  Eigen::Vector3d truth_torso = Eigen::Vector3d::Zero();      // SceneObjects (the layout)
  Eigen::Vector3d simulated_torso = Eigen::Vector3d::Zero();  // the body in the rendered state
  Eigen::Vector3d estimate_torso = Eigen::Vector3d::Zero();   // NaN when not found
  double error_m = 0.0;  // |estimate - truth|; +infinity when not found
  int pixels = 0;        // pixels used
  bool found = false;
  std::string reason;  // why not found (names the object); empty when found
};

struct CameraInputs {
  /// Torso-frame positions in SceneObjects order (NaN for objects not found).
  std::vector<std::pair<std::string, Eigen::Vector3d>> objects;
  std::vector<ObjectEstimate> estimates;  // same order
  double max_error_m = 0.0;               // over all objects; +infinity if any is missing
  /// Empty when every object was found; otherwise one reason per missing object, "; "-joined.
  std::string failure;
  /// The rendered colour and depth when CameraInputsOptions::keep_frame is set; else empty.
  render::Frame frame;
};

/// Renders `data` (a state of `scene`, positions current) from options.camera and estimates
/// each task object. Throws base::InputError for bad options or an unknown camera (the
/// message lists the model's cameras), std::runtime_error if no GL context can be created.
/// Objects that are not seen are reported, not thrown (see the file comment).
CameraInputs EstimateSceneObjects(const sim::Scene& scene, const mjData& data,
                                  const CameraInputsOptions& options = {});

/// The same on scene.MakeInitialState() (which may throw sim::MujocoError, see scene.h).
CameraInputs EstimateSceneObjects(const sim::Scene& scene, const CameraInputsOptions& options = {});

/// inputs.objects if every object was found, else throws std::runtime_error
/// "camera inputs: <failure>".
const std::vector<std::pair<std::string, Eigen::Vector3d>>& RequireAllFound(
    const CameraInputs& inputs);

}  // namespace ltldmp::experiments::robot
