#include "experiments/robot/camera_inputs.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

#include "base/check.h"
#include "base/input_error.h"
#include "experiments/robot/robot_learning.h"
#include "experiments/robot/robot_run.h"
#include "render/renderer.h"

namespace ltldmp::experiments::robot {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Same conversion as render/perception.cc (hue in degrees, saturation and value in [0, 1]).
// What is known about one task object.
struct ObjectModel {
  std::string name;  // SceneObjects name
  int body = -1;     // its body (frame = the point SceneObjects reports)
  const render::ColorSegmentation* color = nullptr;
  double top_above_point_m = 0;  // highest point of the object above the reported point
  // Open box (the container): half the distance between opposite walls' centre lines, m;
  // 0 for solid objects.
  double rim_half_size_m = 0;
};

// Centre (x, y) of a square rim of half size `half` (wall centre lines) from the visible points
// near its top, starting at `start`. Each rim point belongs to the wall it is nearest to and
// says where the centre is along that wall's normal; walls that are not seen (outside the
// image, behind the gripper) say nothing, so a partly hidden rim still gives its centre.
Eigen::Vector2d FitRim(const std::vector<Eigen::Vector3d>& points, double top_z, double half,
                       Eigen::Vector2d centre) {
  constexpr double kRimBand = 0.004;  // below the highest point, m: the rim's top faces
  for (int iteration = 0; iteration < 10; ++iteration) {
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    Eigen::Vector2i count = Eigen::Vector2i::Zero();
    for (const Eigen::Vector3d& p : points) {
      if (p.z() < top_z - kRimBand) continue;
      const Eigen::Vector2d d = p.head<2>() - centre;
      const int axis = std::fabs(d.x()) >= std::fabs(d.y()) ? 0 : 1;
      sum[axis] += p[axis] - (d[axis] >= 0 ? half : -half);
      ++count[axis];
    }
    Eigen::Vector2d next = centre;
    for (int axis = 0; axis < 2; ++axis) {
      if (count[axis] > 0) next[axis] = sum[axis] / count[axis];
    }
    const bool converged = (next - centre).norm() < 1e-6;
    centre = next;
    if (converged) break;
  }
  return centre;
}

// Pixel indices of the object: matching, eroded, in the large 4-connected components.
std::vector<int> Segment(const render::Frame& frame, double far_m,
                         const render::ColorSegmentation& color,
                         const CameraInputsOptions& options) {
  const int w = frame.width, h = frame.height;
  std::vector<uint8_t> mask(static_cast<size_t>(w) * h, 0);
  for (int i = 0; i < w * h; ++i) {
    mask[i] = render::MatchesColor(color, &frame.rgb[3 * static_cast<size_t>(i)]) && frame.depth_m[i] < far_m;
  }
  if (options.erode) {
    std::vector<uint8_t> eroded(mask.size(), 0);
    for (int r = 1; r + 1 < h; ++r) {
      for (int c = 1; c + 1 < w; ++c) {
        const int i = r * w + c;
        eroded[i] = mask[i] && mask[i - 1] && mask[i + 1] && mask[i - w] && mask[i + w];
      }
    }
    mask.swap(eroded);
  }
  // Connected components (4-neighbourhood), by an explicit stack.
  std::vector<int> label(mask.size(), -1);
  std::vector<int> sizes;
  std::vector<int> stack;
  for (int start = 0; start < w * h; ++start) {
    if (!mask[start] || label[start] >= 0) continue;
    const int id = static_cast<int>(sizes.size());
    sizes.push_back(0);
    stack.push_back(start);
    label[start] = id;
    while (!stack.empty()) {
      const int i = stack.back();
      stack.pop_back();
      ++sizes[id];
      const int r = i / w, c = i % w;
      const int neighbours[4] = {c > 0 ? i - 1 : -1, c + 1 < w ? i + 1 : -1, r > 0 ? i - w : -1,
                                 r + 1 < h ? i + w : -1};
      for (int n : neighbours) {
        if (n >= 0 && mask[n] && label[n] < 0) {
          label[n] = id;
          stack.push_back(n);
        }
      }
    }
  }
  std::vector<int> pixels;
  if (sizes.empty()) return pixels;
  const int largest = *std::max_element(sizes.begin(), sizes.end());
  const double keep = options.component_fraction * largest;
  for (int i = 0; i < w * h; ++i) {
    if (label[i] >= 0 && sizes[label[i]] >= keep) pixels.push_back(i);
  }
  return pixels;
}

Eigen::Vector3d BodyInTorso(const sim::Scene& scene, const mjData& data, int body) {
  return Eigen::Vector3d(data.xpos[3 * body], data.xpos[3 * body + 1], data.xpos[3 * body + 2]) -
         scene.layout().world_from_torso;
}

void RequireColor(const render::ColorSegmentation& color, const std::string& field) {
  try {
    color.Validate();
  } catch (const base::InputError& e) {
    throw base::InputError("CameraInputsOptions." + field + ": " + e.what());
  }
}

// The task's objects as the camera looks for them, in SceneObjects order.
std::vector<ObjectModel> TaskObjectModels(const sim::Scene& scene, RobotTask task,
                                          const CameraInputsOptions& options) {
  const sim::SceneSpec& spec = scene.spec();
  std::vector<ObjectModel> models;
  if (task == RobotTask::kPour) {
    const Eigen::Vector3d& inner = spec.pour.container_inner_size;
    if (inner.x() != inner.y()) {
      throw base::InputError(
          "EstimateSceneObjects: SceneSpec.pour.container_inner_size: expected a square "
          "footprint (x == y) for the rim fit, got x " +
          std::to_string(inner.x()) + ", y " + std::to_string(inner.y()));
    }
    models.push_back(
        {"container", scene.container_body(), &options.container,
         spec.pour.container_inner_size.z(),
         0.5 * (spec.pour.container_inner_size.x() + spec.pour.container_wall_thickness_m)});
  } else {
    models.push_back({"bowl", scene.bowl_body(), &options.bowl, spec.reach.bowl_height_m / 2});
    models.push_back(
        {"green", scene.green_cube_body(), &options.green_cube, spec.reach.green_cube_size_m / 2});
    models.push_back(
        {"red", scene.red_cube_body(), &options.red_cube, spec.reach.red_cube_size_m / 2});
  }
  return models;
}

// Where an object found in `pixels` is (world frame): the middle of its points' box in x and
// y (a rim fit for an open box), its top minus the object's height above its reported point.
Eigen::Vector3d LocateInWorld(const render::Frame& frame, const render::CameraPose& camera,
                              const std::vector<int>& pixels, const ObjectModel& object) {
  std::vector<Eigen::Vector3d> points;
  points.reserve(pixels.size());
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(kInf);
  Eigen::Vector3d hi = Eigen::Vector3d::Constant(-kInf);
  for (int i : pixels) {
    const int row = i / frame.width, column = i % frame.width;
    const Eigen::Vector3d p = render::BackProject(camera, frame.width, frame.height, column + 0.5,
                                                  row + 0.5, frame.depth_m[i]);
    points.push_back(p);
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  Eigen::Vector3d world(0.5 * (lo.x() + hi.x()), 0.5 * (lo.y() + hi.y()),
                        hi.z() - object.top_above_point_m);
  if (object.rim_half_size_m > 0.0) {
    world.head<2>() = FitRim(points, hi.z(), object.rim_half_size_m, world.head<2>());
  }
  return world;
}

}  // namespace

void CameraInputsOptions::Validate() const {
  auto require = [](bool ok, const std::string& field, const std::string& expected,
                    const std::string& got) {
    if (!ok) {
      throw base::InputError("CameraInputsOptions." + field + ": expected " + expected + ", got " +
                             got);
    }
  };
  require(!camera.empty(), "camera", "a camera name", "an empty string");
  require(width >= 1, "width", ">= 1", std::to_string(width));
  require(height >= 1, "height", ">= 1", std::to_string(height));
  require(min_pixels >= 1, "min_pixels", ">= 1", std::to_string(min_pixels));
  require(component_fraction > 0.0 && component_fraction <= 1.0, "component_fraction",
          "a value in (0, 1]", std::to_string(component_fraction));
  RequireColor(container, "container");
  RequireColor(bowl, "bowl");
  RequireColor(red_cube, "red_cube");
  RequireColor(green_cube, "green_cube");
}

CameraInputs EstimateSceneObjects(const sim::Scene& scene, const mjData& data,
                                  const CameraInputsOptions& options) {
  options.Validate();
  const mjModel& model = scene.model();
  const sim::SceneSpec& spec = scene.spec();
  const RobotTask task = spec.task == sim::Task::kPour ? RobotTask::kPour : RobotTask::kReach;

  const std::vector<ObjectModel> models = TaskObjectModels(scene, task, options);
  const auto truth = SceneObjects(task, scene.layout());
  LTLDMP_DEMAND_EQ(truth.size(), models.size());  // both list the task's objects

  const render::CameraPose camera = render::GetCameraPose(model, data, options.camera);
  render::RenderOptions render_options;
  render_options.width = options.width;
  render_options.height = options.height;
  render_options.depth = true;
  // MuJoCo writes no depth for translucent geoms (the container, alpha 0.7, and the bowl, 0.8,
  // show the floor's or table's depth), while a real RGB-D sensor returns the surface of such a
  // plastic object. So the frame is rendered from a copy of the model with the task objects
  // opaque; everything else is unchanged.
  sim::MjModelPtr opaque(mj_copyModel(nullptr, &model));
  if (!opaque) throw std::runtime_error("EstimateSceneObjects: mj_copyModel failed");
  for (int g = 0; g < opaque->ngeom; ++g) {
    for (const ObjectModel& object : models) {
      if (opaque->geom_bodyid[g] == object.body) opaque->geom_rgba[4 * g + 3] = 1.0f;
    }
  }
  render::Renderer renderer(*opaque, render_options);
  const render::Frame frame = renderer.Render(data, options.camera);
  // Pixels at (or within a millimetre of) the far plane show nothing.
  const double far_m = renderer.zfar_m() * 0.999;

  CameraInputs result;
  for (size_t k = 0; k < models.size(); ++k) {
    const ObjectModel& object = models[k];
    ObjectEstimate estimate;
    estimate.name = object.name;
    LTLDMP_DEMAND_EQ(truth[k].first, object.name);  // and in the same order
    estimate.truth_torso = truth[k].second;
    estimate.simulated_torso = BodyInTorso(scene, data, object.body);

    const std::vector<int> pixels = Segment(frame, far_m, *object.color, options);
    estimate.pixels = static_cast<int>(pixels.size());
    if (estimate.pixels < options.min_pixels) {
      estimate.found = false;
      estimate.reason = object.name + " not found in camera '" + options.camera +
                        "': " + std::to_string(estimate.pixels) +
                        " pixels of its colour, expected >= " + std::to_string(options.min_pixels);
      estimate.estimate_torso = Eigen::Vector3d::Constant(kNan);
      estimate.error_m = kInf;
      if (!result.failure.empty()) result.failure += "; ";
      result.failure += estimate.reason;
    } else {
      const Eigen::Vector3d world = LocateInWorld(frame, camera, pixels, object);
      estimate.found = true;
      estimate.estimate_torso = world - scene.layout().world_from_torso;
      estimate.error_m = (estimate.estimate_torso - estimate.truth_torso).norm();
    }
    result.max_error_m = std::max(result.max_error_m, estimate.error_m);
    result.objects.emplace_back(object.name, estimate.estimate_torso);
    result.estimates.push_back(std::move(estimate));
  }
  if (options.keep_frame) result.frame = frame;
  return result;
}

CameraInputs EstimateSceneObjects(const sim::Scene& scene, const CameraInputsOptions& options) {
  options.Validate();
  const sim::MjDataPtr data = scene.MakeInitialState();
  return EstimateSceneObjects(scene, *data, options);
}

const std::vector<std::pair<std::string, Eigen::Vector3d>>& RequireAllFound(
    const CameraInputs& inputs) {
  if (!inputs.failure.empty()) throw std::runtime_error("camera inputs: " + inputs.failure);
  return inputs.objects;
}

}  // namespace ltldmp::experiments::robot
