#pragma once
// Off-screen images of a MuJoCo scene: colour and metric depth from a named camera (or the free
// camera), optionally with decorations drawn into the scene (planned and executed paths as
// polylines, translucent constraint regions, a caption). Built on OsmesaContext, so it runs
// without a display. The renderer describes how to draw; the mjData it is given says what.

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "base/input_error.h"

namespace ltldmp::render {

/// One rendered image. Rows run top to bottom, pixels left to right.
struct Frame {
  int width = 0;
  int height = 0;
  /// width * height * 3 bytes, RGB.
  std::vector<uint8_t> rgb;
  /// width * height metres along the camera's optical axis (not along the ray) from the
  /// camera to the surface seen at the pixel; the far clipping distance where nothing was drawn.
  /// Empty when RenderOptions::depth is false.
  std::vector<float> depth_m;
};

struct RenderOptions {
  /// Image size in pixels. Must not exceed the model's offscreen buffer,
  /// <visual><global offwidth=".." offheight=".."/> (MuJoCo's default is 640x480).
  int width = 640;
  int height = 480;
  /// Read the depth buffer back and convert it to metres (extra read-back and conversion time).
  bool depth = true;
  /// Multisample anti-aliasing samples of the offscreen buffer: 0 (off), 2, 4, 8 or 16, or -1
  /// for the model's <visual><quality offsamples/> (MuJoCo's default 4). With Mesa's software
  /// rasteriser 4 samples make a 640x480 frame about 4x slower, so the default is off.
  int multisamples = 0;
  /// Effects that cost render time and are off unless asked for.
  bool shadows = false;
  bool reflections = false;
  bool skybox = false;
  /// Room for geoms added by Decorations on top of the model's own (mjvScene capacity is the
  /// model's geoms plus this).
  int max_decoration_geoms = 4000;

  /// Throws base::InputError naming the bad field ("RenderOptions.width: ...").
  void Validate() const;
};

/// A polyline through 3-D points (world frame, metres), drawn as capsules between consecutive
/// points, e.g. the planned or the executed end-effector path.
struct Path {
  enum class Style { kLine, kCapsule };
  std::vector<Eigen::Vector3d> points;
  /// kLine: GL lines of line_width_px pixels (cheap); kCapsule: shaded capsules of radius_m
  /// (look like tubes, cost about as much as a model geom each).
  Style style = Style::kLine;
  double line_width_px = 3.0;
  /// Colour and opacity, each in [0, 1].
  std::array<float, 4> rgba = {0.1f, 0.3f, 0.9f, 1.0f};
  /// Capsule radius in metres (kCapsule).
  double radius_m = 0.004;
};

/// A constraint region, drawn translucent.
struct Region {
  enum class Shape { kSphere, kBox };
  Shape shape = Shape::kSphere;
  /// Centre in the world frame (metres).
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  /// kSphere: radius in x (y, z unused); kBox: half-extents along world x, y, z. Metres.
  Eigen::Vector3d half_size = Eigen::Vector3d::Constant(0.05);
  std::array<float, 4> rgba = {0.9f, 0.1f, 0.1f, 0.3f};
};

/// Things drawn over the simulated scene.
struct Decorations {
  std::vector<Path> paths;
  std::vector<Region> regions;
  /// Text at the top left of the image; "\n" separates lines. Empty: no caption.
  std::string caption;
};

/// Where the time of the last Render() went, in seconds of wall time.
struct RenderTimings {
  double update_scene_s = 0.0;  // mjv_updateScene and decorations
  double render_s = 0.0;        // mjr_render and the caption; GL work is queued, not finished
  double read_pixels_s = 0.0;   // mjr_readPixels: waits for the GL work, then copies
  double convert_s = 0.0;       // row flip and depth to metres
};

/// Renders one model. Owns an OSMesa context (current on the constructing thread), MuJoCo's
/// scene and GPU-side context. Keep the model alive as long as the Renderer. Use from the thread
/// that constructed it. Construction compiles textures and meshes (tens of milliseconds); reuse
/// one Renderer for every frame of a run.
class Renderer {
 public:
  /// Throws base::InputError if `options` is invalid or asks for an image larger than the
  /// model's offscreen buffer (the message names offwidth/offheight and the values);
  /// std::runtime_error if the GL context cannot be created.
  explicit Renderer(const mjModel& model, RenderOptions options = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Renders the state in `data` (positions must be current: mj_forward or mj_step ran) from
  /// `camera`: the name of a camera in the model, or "free" for MuJoCo's default free camera
  /// looking at the model's centre. Throws base::InputError for an unknown camera (the
  /// message lists the model's cameras) or for decorations that need more than
  /// RenderOptions::max_decoration_geoms geoms or have values out of range.
  Frame Render(const mjData& data, const std::string& camera, const Decorations& decorations = {});

  /// Makes this renderer's GL context current on the calling thread: needed before Render()
  /// when another Renderer was constructed, used or destroyed on the thread since.
  void MakeCurrent();

  /// Clipping distances (metres) of the depth buffer: vis.map.znear/zfar * stat.extent.
  double znear_m() const;
  double zfar_m() const;
  const RenderOptions& options() const { return options_; }
  const RenderTimings& last_timings() const { return timings_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  const mjModel& model_;
  RenderOptions options_;
  RenderTimings timings_;
};

/// Id of camera `name` in `model`. Throws base::InputError("... unknown camera 'x'; the
/// model's cameras are: a, b") if there is none by that name.
int FindCamera(const mjModel& model, const std::string& name);

/// Names of the model's cameras, in id order (unnamed ones as "#<id>").
std::vector<std::string> CameraNames(const mjModel& model);

/// Converts one value of the OpenGL depth buffer (in [0, 1], standard perspective projection
/// between `znear_m` and `zfar_m`) to metres along the optical axis.
double DepthBufferToMetres(double buffer_value, double znear_m, double zfar_m);

}  // namespace ltldmp::render
