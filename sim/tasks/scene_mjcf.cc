#include "sim/tasks/scene_mjcf.h"

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

#include "base/seed_streams.h"
#include "sim/data_dir.h"
#include "sim/mjcf_writer.h"
#include "sim/mujoco_model.h"
#include "sim/robot/pose.h"
#include "sim/robot/pr2_mjcf.h"

namespace ltldmp::sim {
namespace {

// Contact groups (scene.h): balls hit everything, held objects never the robot that holds them.
struct Contact {
  const char* contype;
  const char* conaffinity;
};
constexpr Contact kBallContact{"1", "5"};
constexpr Contact kHeldContact{"4", "1"};
constexpr Contact kTableContact{"1", "1"};
constexpr Contact kNoContact{"0", "0"};
constexpr char kSolref[] = "0.005 1";
// The tool frame in the PR-2 palm link (models/pr2/pr2.urdf, l/r_gripper_tool_joint).
constexpr double kToolInPalm = 0.18;

// Every element of the scene's part writes kSceneDigits (sim/mjcf_writer.h says why).
MjcfElement Element(const char* tag) { return MjcfElement(tag, kSceneDigits); }

MjcfElement& SetContact(MjcfElement& e, Contact contact) {
  return e.Set("contype", contact.contype).Set("conaffinity", contact.conaffinity);
}

MjcfElement Box(const std::string& name, const Eigen::Vector3d& half, const Eigen::Vector3d& pos,
                const Eigen::Quaterniond& quat, const char* rgba, Contact contact) {
  MjcfElement geom = Element("geom");
  geom.Set("name", name)
      .Set("type", "box")
      .Set("size", half)
      .Set("pos", pos)
      .Set("quat", quat)
      .Set("rgba", rgba);
  SetContact(geom, contact).Set("solref", kSolref);
  return geom;
}

// Adds the cup's geoms in the cup frame (centre of the bottom's top face, axis z), moved by
// `offset`.
void AddCupGeoms(const PourSpec& p, const Eigen::Vector3d& offset, MjcfElement& body) {
  const double r = p.cup_inner_radius_m, t = p.cup_wall_thickness_m, h = p.cup_height_m;
  const double tb = p.cup_bottom_thickness_m;
  const int n = p.cup_wall_count;
  const char* rgba = "0.85 0.85 0.9 0.6";
  body.Add(Box("cup_bottom", Eigen::Vector3d(r + t, r + t, tb / 2),
               offset + Eigen::Vector3d(0, 0, -tb / 2), Eigen::Quaterniond::Identity(), rgba,
               kHeldContact));
  // Walls as wide as the outer chord, so neighbours overlap and leave no gap a ball fits through.
  const double half_width = (r + t) * std::tan(M_PI / n);
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n;
    const Eigen::Vector3d pos =
        offset + Eigen::Vector3d((r + t / 2) * std::cos(a), (r + t / 2) * std::sin(a), h / 2);
    body.Add(Box("cup_wall_" + std::to_string(i), Eigen::Vector3d(t / 2, half_width, h / 2), pos,
                 Eigen::Quaterniond(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ())), rgba,
                 kHeldContact));
  }
}

// Adds the container's geoms in its frame (centre of the bottom's top face).
void AddContainerGeoms(const PourSpec& p, MjcfElement& body) {
  const double sx = p.container_inner_size.x(), sy = p.container_inner_size.y();
  const double h = p.container_inner_size.z(), t = p.container_wall_thickness_m;
  const char* rgba = "0.3 0.5 0.8 0.7";
  const Eigen::Quaterniond id = Eigen::Quaterniond::Identity();
  const Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  body.Add(Box("container_bottom", Eigen::Vector3d(sx / 2 + t, sy / 2 + t, t / 2),
               offset + Eigen::Vector3d(0, 0, -t / 2), id, rgba, kHeldContact));
  for (int s = -1; s <= 1; s += 2) {
    const std::string side = s < 0 ? "minus" : "plus";
    body.Add(Box("container_wall_x" + side, Eigen::Vector3d(t / 2, sy / 2 + t, h / 2),
                 offset + Eigen::Vector3d(s * (sx / 2 + t / 2), 0, h / 2), id, rgba, kHeldContact));
    body.Add(Box("container_wall_y" + side, Eigen::Vector3d(sx / 2, t / 2, h / 2),
                 offset + Eigen::Vector3d(0, s * (sy / 2 + t / 2), h / 2), id, rgba, kHeldContact));
  }
}

// A body holding one of the reach scene's objects (markers for the metrics: they do not
// collide, so touching them does not disturb the arm; the metrics report clearance instead).
MjcfElement MarkerBody(const char* name, const Eigen::Vector3d& pos, MjcfElement geom) {
  MjcfElement body = Element("body");
  body.Set("name", name).Set("pos", pos).Add(std::move(geom));
  return body;
}

std::string ReadSceneFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw MujocoError(path + ": cannot open the scene's MJCF part");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Inserts `text` before the first occurrence of `tag`; throws if the tag is missing.
void InsertBefore(std::string& doc, const std::string& tag, const std::string& text,
                  const std::string& path) {
  const size_t at = doc.find(tag);
  if (at == std::string::npos) throw MujocoError(path + ": expected a " + tag + " element");
  doc.insert(at, text);
}

// The generated parts: settings (after the <mujoco> tag), bodies (end of the worldbody),
// actuators and constraints (end of the document).
struct Parts {
  std::string head, bodies, tail;
};

Parts Pr2Parts(const SceneSpec& spec, const std::string& stack) {
  const bool pour = spec.task == Task::kPour;
  const PourSpec& p = spec.pour;
  RobotMjcfOptions robot_options;
  robot_options.torso_lift_m = spec.torso_lift_m;
  robot_options.timestep_s = spec.timestep_s;
  robot_options.njmax = kCompileNjmax;
  robot_options.nconmax = kCompileNconmax;
  const Eigen::Vector3d tool(kToolInPalm, 0, 0);
  if (pour) {
    MjcfElement cup = Element("body");
    cup.Set("name", "cup").Set("pos", Eigen::Vector3d(tool + p.cup_in_tool));
    AddCupGeoms(p, Eigen::Vector3d::Zero(), cup);
    robot_options.attachments["l_gripper_palm_link"] = cup.Text();
    MjcfElement container = Element("body");
    container.Set("name", "container").Set("pos", Eigen::Vector3d(tool + p.container_in_tool));
    AddContainerGeoms(p, container);
    robot_options.attachments["r_gripper_palm_link"] = container.Text();
  }
  const RobotMjcf robot = GeneratePr2Mjcf(robot_options);
  Parts parts;
  parts.head = robot.compiler_and_options + stack + robot.defaults_and_assets;
  parts.bodies = robot.worldbody;
  parts.tail = Element("actuator").AddRaw(robot.actuators).Text();
  if (!robot.contact.empty()) parts.tail += Element("contact").AddRaw(robot.contact).Text();
  return parts;
}

Parts FloatingHandParts(const SceneSpec& spec, const SceneLayout& layout,
                        const std::string& stack) {
  const bool pour = spec.task == Task::kPour;
  const PourSpec& p = spec.pour;
  const Eigen::Vector3d torso = layout.world_from_torso;
  const Eigen::Vector3d left_pos = torso + layout.left_start.head<3>();
  const Eigen::Quaterniond left_quat =
      QuatFromRpy(layout.left_start[3], layout.left_start[4], layout.left_start[5]);
  Parts parts;
  parts.head =
      MjcfText({Element("option").Set("timestep", spec.timestep_s),
                Element("size").Set("njmax", kCompileNjmax).Set("nconmax", kCompileNconmax)}) +
      stack;
  MjcfElement hand_geom = Element("geom");
  hand_geom.Set("type", "sphere").Set("size", "0.01").Set("rgba", "0.9 0.6 0.1 1");
  SetContact(hand_geom, kNoContact);
  // With a cup the tool site rides on the cup (it follows the hand through the weld), so the
  // tracking error measures the weld's lag; without one it is on the hand itself.
  const MjcfElement tool_site = Element("site").Set("name", "l_tool").Set("size", "0.005");
  std::vector<MjcfElement> bodies;
  MjcfElement left_hand = Element("body");
  left_hand.Set("name", "left_hand")
      .Set("mocap", "true")
      .Set("pos", left_pos)
      .Set("quat", left_quat)
      .Add(hand_geom);
  if (!pour) left_hand.Add(tool_site);
  bodies.push_back(std::move(left_hand));
  if (pour) {
    // The cup's body frame is the tool frame, so the weld holds it at the identity pose.
    MjcfElement cup = Element("body");
    cup.Set("name", "cup")
        .Set("pos", left_pos)
        .Set("quat", left_quat)
        .Add(Element("freejoint"))
        .Add(tool_site);
    AddCupGeoms(p, p.cup_in_tool, cup);
    bodies.push_back(std::move(cup));
    parts.tail = Element("equality")
                     .Add(Element("weld")
                              .Set("body1", "left_hand")
                              .Set("body2", "cup")
                              .Set("solref", "0.004 1"))
                     .Text();
    MjcfElement container = Element("body");
    container.Set("name", "container").Set("pos", p.container_in_tool);
    AddContainerGeoms(p, container);
    MjcfElement right_hand = Element("body");
    right_hand.Set("name", "right_hand")
        .Set("pos", Eigen::Vector3d(torso + layout.right_hold.head<3>()))
        .Set("quat", QuatFromRpy(layout.right_hold[3], layout.right_hold[4], layout.right_hold[5]))
        .Add(hand_geom)
        .Add(Element("site").Set("name", "r_tool").Set("size", "0.005"))
        .Add(std::move(container));
    bodies.push_back(std::move(right_hand));
  }
  parts.bodies = MjcfText(bodies);
  return parts;
}

// The balls, in the cup as the layout's start pose holds it.
std::vector<MjcfElement> Balls(const PourSpec& p, const SceneLayout& layout) {
  const Eigen::Vector3d left_pos = layout.world_from_torso + layout.left_start.head<3>();
  const Eigen::Quaterniond left_quat =
      QuatFromRpy(layout.left_start[3], layout.left_start[4], layout.left_start[5]);
  const Eigen::Vector3d cup_origin = left_pos + left_quat * p.cup_in_tool;
  const std::vector<Eigen::Vector3d> lattice = BallLattice(p, layout.seed);
  std::vector<MjcfElement> balls;
  for (int i = 0; i < p.ball_count; ++i) {
    const Eigen::Vector3d c = cup_origin + left_quat * lattice[static_cast<size_t>(i)];
    MjcfElement geom = Element("geom");
    geom.Set("type", "sphere")
        .Set("size", p.ball_radius_m)
        .Set("density", p.ball_density_kg_m3)
        .Set("rgba", "0.95 0.75 0.1 1");
    SetContact(geom, kBallContact).Set("solref", kSolref);
    MjcfElement body = Element("body");
    body.Set("name", "ball_" + std::to_string(i))
        .Set("pos", c)
        .Add(Element("freejoint"))
        .Add(std::move(geom));
    balls.push_back(std::move(body));
  }
  return balls;
}

// The table and the reach scene's objects.
std::vector<MjcfElement> ReachObjects(const SceneSpec& spec, const SceneLayout& layout) {
  const ReachSpec& r = spec.reach;
  const Eigen::Vector3d torso = layout.world_from_torso;
  const Eigen::Vector3d table_top =
      torso +
      TorsoFromBase(Eigen::Vector3d(r.table_center_xy.x(), r.table_center_xy.y(), r.table_height_m),
                    spec.torso_lift_m);
  const double leg = table_top.z();
  std::vector<MjcfElement> bodies;
  MjcfElement table = Element("body");
  table.Set("name", "table")
      .Set("pos", table_top)
      .Add(Box("table_top", Eigen::Vector3d(r.table_size_xy.x() / 2, r.table_size_xy.y() / 2, 0.02),
               Eigen::Vector3d(0, 0, -0.02), Eigen::Quaterniond::Identity(), "0.55 0.4 0.3 1",
               kTableContact))
      .Add(Box("table_base", Eigen::Vector3d(0.05, 0.05, (leg - 0.04) / 2),
               Eigen::Vector3d(0, 0, -0.04 - (leg - 0.04) / 2), Eigen::Quaterniond::Identity(),
               "0.4 0.3 0.2 1", kTableContact));
  bodies.push_back(std::move(table));
  bodies.push_back(MarkerBody(
      "red_cube", torso + layout.red_cube,
      Box("red_cube", Eigen::Vector3d::Constant(r.red_cube_size_m / 2), Eigen::Vector3d::Zero(),
          Eigen::Quaterniond::Identity(), "0.85 0.1 0.1 1", kNoContact)));
  MjcfElement bowl = Element("geom");
  bowl.Set("name", "bowl")
      .Set("type", "cylinder")
      .Set("size", {r.bowl_radius_m, r.bowl_height_m / 2})
      .Set("rgba", "0.5 0.2 0.7 0.8");
  SetContact(bowl, kNoContact);
  bodies.push_back(MarkerBody("bowl", torso + layout.bowl, std::move(bowl)));
  bodies.push_back(MarkerBody(
      "green_cube", torso + layout.green_cube,
      Box("green_cube", Eigen::Vector3d::Constant(r.green_cube_size_m / 2), Eigen::Vector3d::Zero(),
          Eigen::Quaterniond::Identity(), "0.1 0.7 0.2 1", kNoContact)));
  return bodies;
}

}  // namespace

std::string SceneMjcfPath(Task task) {
  return (ScenesDir() / (TaskName(task) + ".xml")).string();
}

std::vector<Eigen::Vector3d> BallLattice(const PourSpec& p, std::uint64_t seed) {
  std::mt19937_64 gen(base::DecorrelatedSeed(seed));  // not the layout's stream
  const double r = p.ball_radius_m;
  const double pitch = 2.0 * r * 1.08;
  const double limit = p.cup_inner_radius_m - r * 1.1;
  std::vector<Eigen::Vector3d> layer;
  for (int j = -50; j <= 50; ++j) {
    for (int i = -50; i <= 50; ++i) {
      const double x = pitch * (i + 0.5 * (j & 1));
      const double y = pitch * j * std::sqrt(3.0) / 2;
      if (std::hypot(x, y) <= limit) layer.emplace_back(x, y, 0);
    }
  }
  std::vector<Eigen::Vector3d> balls;
  for (int k = 0; static_cast<int>(balls.size()) < p.ball_count; ++k) {
    const double z = r * 1.05 + k * pitch;
    const Eigen::Vector3d shift =
        (k & 1) ? Eigen::Vector3d(pitch / 2, 0, 0) : Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& c : layer) {
      if (static_cast<int>(balls.size()) == p.ball_count) break;
      Eigen::Vector3d pos = c + Eigen::Vector3d(0, 0, z);
      if (std::hypot(pos.x() + shift.x(), pos.y()) <= limit) pos += shift;
      pos.x() += UniformFromBits(gen(), -0.03 * r, 0.03 * r);
      pos.y() += UniformFromBits(gen(), -0.03 * r, 0.03 * r);
      balls.push_back(pos);
    }
  }
  return balls;
}

std::string SceneMjcf(const SceneSpec& spec, const SceneLayout& layout, Carrier carrier) {
  spec.Validate();
  const std::string path = SceneMjcfPath(spec.task);
  std::string doc = ReadSceneFile(path);
  // The compiler's stack only; Scene sets the simulation's on the compiled model.
  const std::string stack = Element("size").Set("nstack", 200000).Text();
  Parts parts =
      carrier == Carrier::kPr2 ? Pr2Parts(spec, stack) : FloatingHandParts(spec, layout, stack);
  parts.bodies +=
      MjcfText(spec.task == Task::kPour ? Balls(spec.pour, layout) : ReachObjects(spec, layout));

  // Splice: settings right after the <mujoco ...> tag, bodies at the end of the worldbody,
  // actuators and constraints at the end of the document.
  const size_t open = doc.find("<mujoco");
  const size_t open_end = open == std::string::npos ? open : doc.find('>', open);
  if (open_end == std::string::npos) throw MujocoError(path + ": expected a <mujoco> element");
  doc.insert(open_end + 1, "\n" + parts.head);
  InsertBefore(doc, "</worldbody>", parts.bodies, path);
  InsertBefore(doc, "</mujoco>", parts.tail, path);
  return doc;
}

}  // namespace ltldmp::sim
