#include "render/renderer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <utility>

#include "base/input_error.h"
#include "render/osmesa_context.h"

namespace ltldmp::render {
namespace {

void Require(bool ok, const std::string& field, const std::string& expected,
             const std::string& got) {
  if (!ok) {
    throw base::InputError("RenderOptions." + field + ": expected " + expected + ", got " + got);
  }
}

void CheckRgba(const std::array<float, 4>& rgba, const std::string& where) {
  for (float c : rgba) {
    if (!(c >= 0.0f && c <= 1.0f)) {
      throw base::InputError(where + ".rgba: expected components in [0, 1], got " +
                             std::to_string(c));
    }
  }
}

void CheckFinite(const Eigen::Vector3d& v, const std::string& where) {
  if (!v.allFinite()) {
    throw base::InputError(where + ": expected finite coordinates, got a NaN or inf");
  }
}

}  // namespace

void RenderOptions::Validate() const {
  Require(width >= 1, "width", "a positive number of pixels", std::to_string(width));
  Require(height >= 1, "height", "a positive number of pixels", std::to_string(height));
  Require(multisamples == -1 || multisamples == 0 || multisamples == 2 || multisamples == 4 ||
              multisamples == 8 || multisamples == 16,
          "multisamples", "-1 (the model's), 0, 2, 4, 8 or 16", std::to_string(multisamples));
  Require(max_decoration_geoms >= 0, "max_decoration_geoms", ">= 0",
          std::to_string(max_decoration_geoms));
}

std::vector<std::string> CameraNames(const mjModel& model) {
  std::vector<std::string> names;
  for (int i = 0; i < model.ncam; ++i) {
    const char* name = mj_id2name(&model, mjOBJ_CAMERA, i);
    names.push_back(name != nullptr && name[0] != '\0' ? std::string(name)
                                                       : "#" + std::to_string(i));
  }
  return names;
}

int FindCamera(const mjModel& model, const std::string& name) {
  const int id = mj_name2id(&model, mjOBJ_CAMERA, name.c_str());
  if (id >= 0) return id;
  std::string list;
  for (const std::string& n : CameraNames(model)) list += (list.empty() ? "" : ", ") + n;
  throw base::InputError("unknown camera '" + name +
                         "'; the model's cameras are: " + (list.empty() ? "(none)" : list) +
                         " (Renderer::Render also accepts \"free\")");
}

double DepthBufferToMetres(double buffer_value, double znear_m, double zfar_m) {
  // Inverse of the perspective depth mapping of glFrustum(znear, zfar): buffer 0 at znear,
  // 1 at zfar, hyperbolic in between.
  return znear_m * zfar_m / (zfar_m - buffer_value * (zfar_m - znear_m));
}

struct Renderer::Impl {
  explicit Impl(int width, int height) : gl(width, height) {}
  ~Impl() {
    // MuJoCo's GL objects must be freed with their context current.
    try {
      gl.MakeCurrent();
    } catch (...) {
    }
    mjr_freeContext(&context);
    mjv_freeScene(&scene);
  }

  OsmesaContext gl;
  mjvScene scene;
  mjrContext context;
  mjvOption option;
  std::vector<uint8_t> rgb_bottom_up;
  std::vector<float> depth_bottom_up;
};

Renderer::Renderer(const mjModel& model, RenderOptions options)
    : model_(model), options_(std::move(options)) {
  options_.Validate();
  const int offwidth = model.vis.global.offwidth;
  const int offheight = model.vis.global.offheight;
  if (options_.width > offwidth || options_.height > offheight) {
    throw base::InputError(
        "Renderer: requested image " + std::to_string(options_.width) + "x" +
        std::to_string(options_.height) + " exceeds the model's offscreen buffer " +
        std::to_string(offwidth) + "x" + std::to_string(offheight) +
        "; expected RenderOptions.width <= offwidth and height <= offheight, or enlarge the "
        "buffer in the MJCF: <visual><global offwidth=\"" +
        std::to_string(options_.width) + "\" offheight=\"" + std::to_string(options_.height) +
        "\"/></visual>");
  }
  impl_ = std::make_unique<Impl>(options_.width, options_.height);
  mjv_defaultScene(&impl_->scene);
  mjr_defaultContext(&impl_->context);
  mjv_defaultOption(&impl_->option);
  mjv_makeScene(&model, &impl_->scene, model.ngeom + 200 + options_.max_decoration_geoms);
  // mjr_makeContext reads the multisample count from the model; a shallow copy of the struct
  // (sharing every array) changes it without touching the caller's model.
  mjModel for_context = model;
  if (options_.multisamples >= 0) for_context.vis.quality.offsamples = options_.multisamples;
  // Without shadows the shadow map (MuJoCo's default 4096x4096) is never used; allocating it
  // costs software GL a large part of the set-up time.
  if (!options_.shadows) for_context.vis.quality.shadowsize = 0;
  mjr_makeContext(&for_context, &impl_->context, mjFONTSCALE_150);
  if (impl_->context.offWidth < options_.width || impl_->context.offHeight < options_.height) {
    throw std::runtime_error(
        "Renderer: MuJoCo created a " + std::to_string(impl_->context.offWidth) + "x" +
        std::to_string(impl_->context.offHeight) +
        " offscreen buffer, smaller than the requested " + std::to_string(options_.width) + "x" +
        std::to_string(options_.height));
  }
  mjr_setBuffer(mjFB_OFFSCREEN, &impl_->context);
  if (impl_->context.currentBuffer != mjFB_OFFSCREEN) {
    throw std::runtime_error("Renderer: MuJoCo's offscreen framebuffer is not available");
  }
  mjvScene& scene = impl_->scene;
  scene.flags[mjRND_SHADOW] = options_.shadows ? 1 : 0;
  scene.flags[mjRND_REFLECTION] = options_.reflections ? 1 : 0;
  scene.flags[mjRND_SKYBOX] = options_.skybox ? 1 : 0;
  scene.flags[mjRND_FOG] = 0;
  scene.flags[mjRND_HAZE] = 0;
  const size_t pixels = static_cast<size_t>(options_.width) * options_.height;
  impl_->rgb_bottom_up.resize(3 * pixels);
  if (options_.depth) impl_->depth_bottom_up.resize(pixels);
}

Renderer::~Renderer() = default;

double Renderer::znear_m() const { return model_.vis.map.znear * model_.stat.extent; }
double Renderer::zfar_m() const { return model_.vis.map.zfar * model_.stat.extent; }

void Renderer::MakeCurrent() { impl_->gl.MakeCurrent(); }

namespace {

mjvCamera MakeCamera(const mjModel& model, const std::string& camera) {
  mjvCamera cam;
  mjv_defaultCamera(&cam);
  if (camera == "free") {
    mjv_defaultFreeCamera(&model, &cam);
  } else {
    cam.type = mjCAMERA_FIXED;
    cam.fixedcamid = FindCamera(model, camera);
  }
  return cam;
}

void CheckPath(const Path& path, const std::string& where) {
  CheckRgba(path.rgba, where);
  if (!(path.line_width_px > 0.0) || !std::isfinite(path.line_width_px)) {
    throw base::InputError(where + ".line_width_px: expected a positive width, got " +
                           std::to_string(path.line_width_px));
  }
  if (!(path.radius_m > 0.0) || !std::isfinite(path.radius_m)) {
    throw base::InputError(where + ".radius_m: expected a positive radius, got " +
                           std::to_string(path.radius_m));
  }
  for (const Eigen::Vector3d& p : path.points) CheckFinite(p, where + ".points");
}

void CheckRegion(const Region& region, const std::string& where) {
  CheckRgba(region.rgba, where);
  CheckFinite(region.center, where + ".center");
  const int used = region.shape == Region::Shape::kSphere ? 1 : 3;
  if (!(region.half_size.head(used).minCoeff() > 0.0) || !region.half_size.allFinite()) {
    throw base::InputError(where + ".half_size: expected positive sizes, got (" +
                           std::to_string(region.half_size.x()) + ", " +
                           std::to_string(region.half_size.y()) + ", " +
                           std::to_string(region.half_size.z()) + ")");
  }
}

// Checks the decorations before anything is drawn; returns the geoms they need (one per
// segment of a path, one per region), at most `max_geoms`.
int CheckDecorations(const Decorations& decorations, int max_geoms) {
  int extra = 0;
  for (size_t i = 0; i < decorations.paths.size(); ++i) {
    const Path& path = decorations.paths[i];
    CheckPath(path, "Decorations.paths[" + std::to_string(i) + "]");
    if (path.points.size() > 1) extra += static_cast<int>(path.points.size()) - 1;
  }
  for (size_t i = 0; i < decorations.regions.size(); ++i) {
    CheckRegion(decorations.regions[i], "Decorations.regions[" + std::to_string(i) + "]");
    ++extra;
  }
  if (extra > max_geoms) {
    throw base::InputError("Renderer::Render: decorations need " + std::to_string(extra) +
                           " geoms; expected at most RenderOptions.max_decoration_geoms = " +
                           std::to_string(max_geoms));
  }
  return extra;
}

// Appends the decorations' geoms to the scene (which has room for them).
void AddDecorationGeoms(const Decorations& decorations, mjvScene& scene) {
  const mjtNum unit[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  const mjtNum unused_size[3] = {0.01, 0.01, 0.01};
  for (const Path& path : decorations.paths) {
    for (size_t k = 1; k < path.points.size(); ++k) {
      const Eigen::Vector3d& a = path.points[k - 1];
      const Eigen::Vector3d& b = path.points[k];
      mjvGeom* geom = &scene.geoms[scene.ngeom++];
      const bool line = path.style == Path::Style::kLine;
      const int type = line ? mjGEOM_LINE : mjGEOM_CAPSULE;
      mjv_initGeom(geom, type, unused_size, a.data(), unit, path.rgba.data());
      if ((b - a).norm() < 1e-9) {
        // A zero-length segment: mjv_makeConnector's direction would be undefined.
        geom->type = mjGEOM_SPHERE;
        geom->size[0] = geom->size[1] = geom->size[2] = static_cast<float>(path.radius_m);
      } else {
        mjv_makeConnector(geom, type, line ? path.line_width_px : path.radius_m, a.x(), a.y(),
                          a.z(), b.x(), b.y(), b.z());
      }
      geom->category = mjCAT_DECOR;
    }
  }
  for (const Region& region : decorations.regions) {
    mjvGeom* geom = &scene.geoms[scene.ngeom++];
    const bool sphere = region.shape == Region::Shape::kSphere;
    const mjtNum size[3] = {region.half_size.x(),
                            sphere ? region.half_size.x() : region.half_size.y(),
                            sphere ? region.half_size.x() : region.half_size.z()};
    mjv_initGeom(geom, sphere ? mjGEOM_SPHERE : mjGEOM_BOX, size, region.center.data(), unit,
                 region.rgba.data());
    geom->category = mjCAT_DECOR;
  }
}

// The frame from GL's buffers, whose rows run bottom to top (Frame rows top to bottom); depth
// (when `depth` is not null) from buffer values to metres between znear_m and zfar_m.
Frame TopDownFrame(int width, int height, const std::vector<uint8_t>& rgb_bottom_up,
                   const std::vector<float>* depth_bottom_up, double znear_m, double zfar_m) {
  Frame frame;
  frame.width = width;
  frame.height = height;
  const size_t w = static_cast<size_t>(width);
  const size_t h = static_cast<size_t>(height);
  frame.rgb.resize(3 * w * h);
  for (size_t row = 0; row < h; ++row) {
    std::memcpy(&frame.rgb[3 * w * row], &rgb_bottom_up[3 * w * (h - 1 - row)], 3 * w);
  }
  if (depth_bottom_up != nullptr) {
    frame.depth_m.resize(w * h);
    for (size_t row = 0; row < h; ++row) {
      const float* src = &(*depth_bottom_up)[w * (h - 1 - row)];
      float* dst = &frame.depth_m[w * row];
      for (size_t col = 0; col < w; ++col) {
        dst[col] = static_cast<float>(DepthBufferToMetres(src[col], znear_m, zfar_m));
      }
    }
  }
  return frame;
}

}  // namespace

Frame Renderer::Render(const mjData& data, const std::string& camera,
                       const Decorations& decorations) {
  mjvCamera cam = MakeCamera(model_, camera);
  const int extra = CheckDecorations(decorations, options_.max_decoration_geoms);

  using Clock = std::chrono::steady_clock;
  auto seconds = [](Clock::time_point a, Clock::time_point b) {
    return std::chrono::duration<double>(b - a).count();
  };
  const Clock::time_point t0 = Clock::now();
  impl_->gl.MakeCurrent();
  mjvScene& scene = impl_->scene;
  // mjv_updateScene only reads the state, but its signature takes mjData* (MuJoCo 2.2.2).
  mjv_updateScene(&model_, const_cast<mjData*>(&data), &impl_->option, nullptr, &cam, mjCAT_ALL,
                  &scene);
  if (scene.maxgeom - scene.ngeom < extra) {
    throw base::InputError("Renderer::Render: the scene has room for " +
                           std::to_string(scene.maxgeom - scene.ngeom) +
                           " more geoms, the decorations need " + std::to_string(extra));
  }
  AddDecorationGeoms(decorations, scene);

  const Clock::time_point t1 = Clock::now();
  const mjrRect viewport = {0, 0, options_.width, options_.height};
  mjr_setBuffer(mjFB_OFFSCREEN, &impl_->context);
  mjr_render(viewport, &scene, &impl_->context);
  if (!decorations.caption.empty()) {
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, decorations.caption.c_str(), "",
                &impl_->context);
  }
  const Clock::time_point t2 = Clock::now();
  mjr_readPixels(impl_->rgb_bottom_up.data(),
                 options_.depth ? impl_->depth_bottom_up.data() : nullptr, viewport,
                 &impl_->context);

  const Clock::time_point t3 = Clock::now();
  Frame frame =
      TopDownFrame(options_.width, options_.height, impl_->rgb_bottom_up,
                   options_.depth ? &impl_->depth_bottom_up : nullptr, znear_m(), zfar_m());
  const Clock::time_point t4 = Clock::now();
  timings_.update_scene_s = seconds(t0, t1);
  timings_.render_s = seconds(t1, t2);
  timings_.read_pixels_s = seconds(t2, t3);
  timings_.convert_s = seconds(t3, t4);
  return frame;
}

}  // namespace ltldmp::render
