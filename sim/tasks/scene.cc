#include "sim/tasks/scene.h"

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>

#include "sim/robot/arm_ik.h"
#include "sim/robot/execute.h"
#include "sim/robot/pr2_mjcf.h"

namespace ltldmp::sim {
namespace {

// Contact groups, see the header.
constexpr char kBallContact[] = "contype=\"1\" conaffinity=\"5\"";
constexpr char kHeldContact[] = "contype=\"4\" conaffinity=\"1\"";
constexpr char kSolref[] = "solref=\"0.005 1\"";
// The tool frame in the PR-2 palm link (models/pr2/pr2.urdf, l/r_gripper_tool_joint).
constexpr double kToolInPalm = 0.18;

std::string Num(double v) {
  std::ostringstream out;
  out.precision(12);
  out << v;
  return out.str();
}

std::string Vec(const Eigen::Vector3d& v) {
  return Num(v.x()) + " " + Num(v.y()) + " " + Num(v.z());
}

std::string Quat(const Eigen::Quaterniond& q) {
  return Num(q.w()) + " " + Num(q.x()) + " " + Num(q.y()) + " " + Num(q.z());
}

Eigen::Quaterniond QuatFromRpy(double roll, double pitch, double yaw) {
  return Eigen::Quaterniond(RotationFromRpy(roll, pitch, yaw));
}

std::string Box(const std::string& name, const Eigen::Vector3d& half, const Eigen::Vector3d& pos,
                const Eigen::Quaterniond& quat, const std::string& rgba,
                const std::string& contact) {
  return "<geom name=\"" + name + "\" type=\"box\" size=\"" + Vec(half) + "\" pos=\"" + Vec(pos) +
         "\" quat=\"" + Quat(quat) + "\" rgba=\"" + rgba + "\" " + contact + " " + kSolref + "/>\n";
}

// The cup's geoms in the cup frame (centre of the bottom's top face, axis z).
std::string CupGeoms(const PourSpec& p, const Eigen::Vector3d& offset) {
  const double r = p.cup_inner_radius_m, t = p.cup_wall_thickness_m, h = p.cup_height_m;
  const double tb = p.cup_bottom_thickness_m;
  const int n = p.cup_wall_count;
  const std::string rgba = "0.85 0.85 0.9 0.6";
  std::string xml = Box("cup_bottom", Eigen::Vector3d(r + t, r + t, tb / 2),
                        offset + Eigen::Vector3d(0, 0, -tb / 2), Eigen::Quaterniond::Identity(),
                        rgba, kHeldContact);
  // Walls as wide as the outer chord, so neighbours overlap and leave no gap a ball fits through.
  const double half_width = (r + t) * std::tan(M_PI / n);
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n;
    const Eigen::Vector3d pos =
        offset + Eigen::Vector3d((r + t / 2) * std::cos(a), (r + t / 2) * std::sin(a), h / 2);
    xml +=
        Box("cup_wall_" + std::to_string(i), Eigen::Vector3d(t / 2, half_width, h / 2), pos,
            Eigen::Quaterniond(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ())), rgba, kHeldContact);
  }
  return xml;
}

// The container's geoms in its frame (centre of the bottom's top face).
std::string ContainerGeoms(const PourSpec& p, const Eigen::Vector3d& offset) {
  const double sx = p.container_inner_size.x(), sy = p.container_inner_size.y();
  const double h = p.container_inner_size.z(), t = p.container_wall_thickness_m;
  const std::string rgba = "0.3 0.5 0.8 0.7";
  const Eigen::Quaterniond id = Eigen::Quaterniond::Identity();
  std::string xml = Box("container_bottom", Eigen::Vector3d(sx / 2 + t, sy / 2 + t, t / 2),
                        offset + Eigen::Vector3d(0, 0, -t / 2), id, rgba, kHeldContact);
  for (int s = -1; s <= 1; s += 2) {
    const std::string side = s < 0 ? "minus" : "plus";
    xml += Box("container_wall_x" + side, Eigen::Vector3d(t / 2, sy / 2 + t, h / 2),
               offset + Eigen::Vector3d(s * (sx / 2 + t / 2), 0, h / 2), id, rgba, kHeldContact);
    xml += Box("container_wall_y" + side, Eigen::Vector3d(sx / 2, t / 2, h / 2),
               offset + Eigen::Vector3d(0, s * (sy / 2 + t / 2), h / 2), id, rgba, kHeldContact);
  }
  return xml;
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

int Id(const mjModel& m, mjtObj type, const std::string& name) {
  const int id = mj_name2id(&m, type, name.c_str());
  if (id < 0) throw MujocoError("scene: generated model lacks '" + name + "'");
  return id;
}

// Ball centres in the cup frame: hexagonal layers from the bottom up, slightly jittered so the
// stack collapses into a random packing instead of balancing in columns.
std::vector<Eigen::Vector3d> BallLattice(const PourSpec& p, std::uint64_t seed) {
  std::mt19937_64 gen(seed ^ 0x9e3779b97f4a7c15ULL);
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

}  // namespace

std::string SceneMjcfPath(Task task) {
  return std::string(LTLDMP_SCENES_DIR) + "/" + TaskName(task) + ".xml";
}

void Scene::ToolPoseInWorld(const Pose6& pose_torso, double position[3], double quat[4]) const {
  const Eigen::Vector3d p = layout_.world_from_torso + pose_torso.head<3>();
  const Eigen::Quaterniond q = QuatFromRpy(pose_torso[3], pose_torso[4], pose_torso[5]);
  for (int i = 0; i < 3; ++i) position[i] = p[i];
  quat[0] = q.w();
  quat[1] = q.x();
  quat[2] = q.y();
  quat[3] = q.z();
}

Scene::Scene(const SceneSpec& spec, const SceneLayout& layout, Carrier carrier)
    : spec_(spec), layout_(layout), carrier_(carrier) {
  spec_.Validate();
  const std::string path = SceneMjcfPath(spec_.task);
  std::string doc = ReadSceneFile(path);
  const bool pour = spec_.task == Task::kPour;
  const PourSpec& p = spec_.pour;
  const Eigen::Vector3d torso = layout_.world_from_torso;
  const Eigen::Vector3d left_pos = torso + layout_.left_start.head<3>();
  const Eigen::Quaterniond left_quat =
      QuatFromRpy(layout_.left_start[3], layout_.left_start[4], layout_.left_start[5]);

  // Room for contacts and constraint rows. The scripted pours (20 seeds, both carriers,
  // tip-early and careful) peaked at 2.85 contacts per ball (285 with 100 balls), a fast learned
  // pour at over 4 per ball (it overflowed 1600 rows = 400 contacts), hence 4 N + 100 contacts.
  // A condim-3 contact takes 4 pyramid rows and the rest is small (6 weld rows, at most 14 arm
  // joint limits), so 4 rows per contact + 50 is all the rows the contacts can ever need:
  // contacts run out first, and running out of either is a MuJoCo warning that stops an
  // episode. Tight on purpose: mjData holds njmax x njmax and njmax x nv arrays (the old
  // 24 N + 400 rows made ~135 MB per mjData with 100 balls).
  const int nconmax = pour ? 4 * p.ball_count + 100 : 100;
  const int njmax = pour ? 4 * nconmax + 50 : 400;
  // The document is compiled with tiny njmax / nconmax and the real sizes are set on the
  // compiled model: MuJoCo's compiler builds a throw-away mjData of the document's size (8 % of
  // a pour's CPU time with the full size), and sizes are only read when an mjData is made.
  const int compile_njmax = 64, compile_nconmax = 16;
  const std::string stack = "<size nstack=\"200000\"/>\n";  // compiling only; see below

  std::string head, bodies, tail;
  if (carrier_ == Carrier::kPr2) {
    RobotMjcfOptions robot_options;
    robot_options.torso_lift_m = spec_.torso_lift_m;
    robot_options.timestep_s = spec_.timestep_s;
    robot_options.njmax = compile_njmax;
    robot_options.nconmax = compile_nconmax;
    const Eigen::Vector3d tool(kToolInPalm, 0, 0);
    if (pour) {
      robot_options.attachments["l_gripper_palm_link"] =
          "<body name=\"cup\" pos=\"" + Vec(tool + p.cup_in_tool) + "\">\n" +
          CupGeoms(p, Eigen::Vector3d::Zero()) + "</body>\n";
      robot_options.attachments["r_gripper_palm_link"] =
          "<body name=\"container\" pos=\"" + Vec(tool + p.container_in_tool) + "\">\n" +
          ContainerGeoms(p, Eigen::Vector3d::Zero()) + "</body>\n";
    }
    const RobotMjcf robot = GeneratePr2Mjcf(robot_options);
    head = robot.compiler_and_options + stack + robot.defaults_and_assets;
    bodies = robot.worldbody;
    tail = "<actuator>\n" + robot.actuators + "</actuator>\n";
    if (!robot.contact.empty()) tail += "<contact>\n" + robot.contact + "</contact>\n";
  } else {
    head = "<option timestep=\"" + Num(spec_.timestep_s) + "\"/>\n<size njmax=\"" +
           std::to_string(compile_njmax) + "\" nconmax=\"" + std::to_string(compile_nconmax) +
           "\"/>\n" + stack;
    const std::string hand_geom =
        "<geom type=\"sphere\" size=\"0.01\" rgba=\"0.9 0.6 0.1 1\" contype=\"0\" "
        "conaffinity=\"0\"/>\n";
    // With a cup the tool site rides on the cup (it follows the hand through the weld), so the
    // tracking error measures the weld's lag; without one it is on the hand itself.
    const std::string tool_site = "<site name=\"l_tool\" size=\"0.005\"/>\n";
    bodies += "<body name=\"left_hand\" mocap=\"true\" pos=\"" + Vec(left_pos) + "\" quat=\"" +
              Quat(left_quat) + "\">\n" + hand_geom + (pour ? "" : tool_site) + "</body>\n";
    if (pour) {
      // The cup's body frame is the tool frame, so the weld holds it at the identity pose.
      bodies += "<body name=\"cup\" pos=\"" + Vec(left_pos) + "\" quat=\"" + Quat(left_quat) +
                "\">\n<freejoint/>\n" + tool_site + CupGeoms(p, p.cup_in_tool) + "</body>\n";
      tail +=
          "<equality>\n<weld body1=\"left_hand\" body2=\"cup\" solref=\"0.004 1\"/>\n"
          "</equality>\n";
      const Eigen::Vector3d right_pos = torso + layout_.right_hold.head<3>();
      const Eigen::Quaterniond right_quat =
          QuatFromRpy(layout_.right_hold[3], layout_.right_hold[4], layout_.right_hold[5]);
      bodies += "<body name=\"right_hand\" pos=\"" + Vec(right_pos) + "\" quat=\"" +
                Quat(right_quat) + "\">\n" + hand_geom +
                "<site name=\"r_tool\" size=\"0.005\"/>\n<body name=\"container\" pos=\"" +
                Vec(p.container_in_tool) + "\">\n" + ContainerGeoms(p, Eigen::Vector3d::Zero()) +
                "</body>\n</body>\n";
    }
  }

  if (pour) {
    const Eigen::Vector3d cup_origin = left_pos + left_quat * p.cup_in_tool;
    const std::vector<Eigen::Vector3d> lattice = BallLattice(p, layout_.seed);
    for (int i = 0; i < p.ball_count; ++i) {
      const Eigen::Vector3d c = cup_origin + left_quat * lattice[static_cast<size_t>(i)];
      bodies += "<body name=\"ball_" + std::to_string(i) + "\" pos=\"" + Vec(c) +
                "\">\n<freejoint/>\n<geom type=\"sphere\" size=\"" + Num(p.ball_radius_m) +
                "\" density=\"" + Num(p.ball_density_kg_m3) + "\" rgba=\"0.95 0.75 0.1 1\" " +
                kBallContact + " " + kSolref + "/>\n</body>\n";
    }
  } else {
    const ReachSpec& r = spec_.reach;
    const Eigen::Vector3d table_top =
        torso + TorsoFromBase(
                    Eigen::Vector3d(r.table_center_xy.x(), r.table_center_xy.y(), r.table_height_m),
                    spec_.torso_lift_m);
    const double leg = table_top.z();
    bodies +=
        "<body name=\"table\" pos=\"" + Vec(table_top) + "\">\n" +
        Box("table_top", Eigen::Vector3d(r.table_size_xy.x() / 2, r.table_size_xy.y() / 2, 0.02),
            Eigen::Vector3d(0, 0, -0.02), Eigen::Quaterniond::Identity(), "0.55 0.4 0.3 1",
            "contype=\"1\" conaffinity=\"1\"") +
        Box("table_base", Eigen::Vector3d(0.05, 0.05, (leg - 0.04) / 2),
            Eigen::Vector3d(0, 0, -0.04 - (leg - 0.04) / 2), Eigen::Quaterniond::Identity(),
            "0.4 0.3 0.2 1", "contype=\"1\" conaffinity=\"1\"") +
        "</body>\n";
    // The objects are markers for the metrics: they do not collide, so touching them does not
    // disturb the arm (the metrics report clearance instead).
    const std::string none = "contype=\"0\" conaffinity=\"0\"";
    bodies += "<body name=\"red_cube\" pos=\"" + Vec(torso + layout_.red_cube) + "\">\n" +
              Box("red_cube", Eigen::Vector3d::Constant(r.red_cube_size_m / 2),
                  Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity(), "0.85 0.1 0.1 1", none) +
              "</body>\n";
    bodies += "<body name=\"bowl\" pos=\"" + Vec(torso + layout_.bowl) +
              "\">\n<geom name=\"bowl\" type=\"cylinder\" size=\"" + Num(r.bowl_radius_m) + " " +
              Num(r.bowl_height_m / 2) + "\" rgba=\"0.5 0.2 0.7 0.8\" " + none + "/>\n</body>\n";
    bodies += "<body name=\"green_cube\" pos=\"" + Vec(torso + layout_.green_cube) + "\">\n" +
              Box("green_cube", Eigen::Vector3d::Constant(r.green_cube_size_m / 2),
                  Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity(), "0.1 0.7 0.2 1", none) +
              "</body>\n";
  }

  // Splice: settings right after the <mujoco ...> tag, bodies at the end of the worldbody,
  // actuators and constraints at the end of the document.
  const size_t open = doc.find("<mujoco");
  const size_t open_end = open == std::string::npos ? open : doc.find('>', open);
  if (open_end == std::string::npos) throw MujocoError(path + ": expected a <mujoco> element");
  doc.insert(open_end + 1, "\n" + head);
  InsertBefore(doc, "</worldbody>", bodies, path);
  InsertBefore(doc, "</mujoco>", tail, path);
  mjcf_ = doc;
  model_ = LoadMjcfString(mjcf_, "scene " + TaskName(spec_.task), LTLDMP_SCENES_DIR);
  model_->njmax = njmax;
  model_->nconmax = nconmax;
  // The CG solver's stack: every pour step used exactly 25 doubles per dof (maxuse_stack 15350
  // with the PR-2 and 100 balls, 15150 / 30150 with floating hands and 100 / 200 balls, all
  // 20 scripted seeds), so twice that plus some. Newton would need ~3 nv^2 (1.9 M doubles with
  // 100 balls) and stops with MuJoCo's "Stack overflow" error, not silently.
  model_->nstack = 50 * model_->nv + 10000;

  const mjModel& m = *model_;
  tool_site_ = Id(m, mjOBJ_SITE, "l_tool");
  if (carrier_ == Carrier::kFloatingHands) {
    hand_mocap_ = m.body_mocapid[Id(m, mjOBJ_BODY, "left_hand")];
  } else {
    torso_body_ = Id(m, mjOBJ_BODY, kTorsoBody);
    for (Arm arm : {Arm::kLeft, Arm::kRight}) arm_controllers_.emplace_back(m, arm);
  }
  if (pour) {
    cup_body_ = Id(m, mjOBJ_BODY, "cup");
    if (carrier_ == Carrier::kFloatingHands) cup_offset_ = p.cup_in_tool;
    container_body_ = Id(m, mjOBJ_BODY, "container");
    for (int i = 0; i < p.ball_count; ++i) {
      ball_bodies_.push_back(Id(m, mjOBJ_BODY, "ball_" + std::to_string(i)));
    }
  } else {
    red_cube_body_ = Id(m, mjOBJ_BODY, "red_cube");
    bowl_body_ = Id(m, mjOBJ_BODY, "bowl");
    green_cube_body_ = Id(m, mjOBJ_BODY, "green_cube");
  }
}

void Scene::CupFrame(const mjData& data, Eigen::Vector3d& position,
                     Eigen::Matrix3d& rotation) const {
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> xmat(data.xmat +
                                                                            9 * cup_body_);
  rotation = xmat;
  position = Eigen::Map<const Eigen::Vector3d>(data.xpos + 3 * cup_body_) + rotation * cup_offset_;
}

void Scene::MoveArmsToStart(mjData* data) const {
  ExecutionOptions options;
  options.arm = Arm::kLeft;
  if (const auto issue = MoveArmTo(*model_, *data, layout_.left_start, options)) {
    throw MujocoError("scene " + TaskName(spec_.task) +
                      ": left arm cannot reach the start pose: " + issue->what);
  }
  if (spec_.task == Task::kPour) {
    options.arm = Arm::kRight;
    if (const auto issue = MoveArmTo(*model_, *data, layout_.right_hold, options)) {
      throw MujocoError("scene " + TaskName(spec_.task) +
                        ": right arm cannot reach the container pose: " + issue->what);
    }
  }
}

void Scene::Step(mjData* data) const {
  if (carrier_ == Carrier::kFloatingHands) {
    mj_step(model_.get(), data);
    return;
  }
  // The arm controllers hold the arms where MoveArmsToStart or the executor left them; their
  // integral terms take up the balls' weight while they settle.
  mj_step1(model_.get(), data);
  for (const ArmController& controller : arm_controllers_) controller.Hold(*data);
  mj_step2(model_.get(), data);
}

MjDataPtr Scene::MakeInitialState() const {
  const mjModel& m = *model_;
  MjDataPtr data = MakeData(m);
  mjData* d = data.get();
  double pos[3], quat[4];
  ToolPoseInWorld(layout_.left_start, pos, quat);
  if (carrier_ == Carrier::kFloatingHands) {
    mju_copy3(d->mocap_pos + 3 * hand_mocap_, pos);
    mju_copy4(d->mocap_quat + 4 * hand_mocap_, quat);
    if (cup_body_ >= 0) {
      const int adr = m.jnt_qposadr[m.body_jntadr[cup_body_]];
      mju_copy3(d->qpos + adr, pos);
      mju_copy4(d->qpos + adr + 3, quat);
    }
  } else {
    MoveArmsToStart(d);
  }
  mj_forward(&m, d);
  if (spec_.task != Task::kPour) return data;

  Eigen::Vector3d cup_origin;
  Eigen::Matrix3d cup_rotation;
  CupFrame(*d, cup_origin, cup_rotation);
  const std::vector<Eigen::Vector3d> lattice = BallLattice(spec_.pour, layout_.seed);
  for (size_t i = 0; i < ball_bodies_.size(); ++i) {
    const int adr = m.jnt_qposadr[m.body_jntadr[ball_bodies_[i]]];
    const Eigen::Vector3d c = cup_origin + cup_rotation * lattice[i];
    for (int k = 0; k < 3; ++k) d->qpos[adr + k] = c[k];
    d->qpos[adr + 3] = 1;
    d->qpos[adr + 4] = d->qpos[adr + 5] = d->qpos[adr + 6] = 0;
  }
  mju_zero(d->qvel, m.nv);
  const int steps = static_cast<int>(std::lround(spec_.pour.settle_s / m.opt.timestep));
  for (int s = 0; s < steps; ++s) {
    Step(d);
    const std::string warnings = DescribeWarnings(*d);
    if (!warnings.empty()) {
      throw MujocoError("scene " + TaskName(spec_.task) +
                        ": MuJoCo warned while the balls settled (step " + std::to_string(s) +
                        "): " + warnings);
    }
  }
  d->time = 0;
  return data;
}

}  // namespace ltldmp::sim
