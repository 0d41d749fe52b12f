#include "sim/robot/pr2_mjcf.h"

#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <functional>
#include <iomanip>
#include <set>
#include <sstream>
#include <stdexcept>

namespace ltldmp::sim {
namespace {

constexpr double kFingerLengthM = 0.09137;  // l_gripper_l_finger_tip_joint origin x in the URDF
constexpr std::array<const char*, 7> kArmJointSuffixes = {
    "shoulder_pan_joint", "shoulder_lift_joint", "upper_arm_roll_joint", "elbow_flex_joint",
    "forearm_roll_joint", "wrist_flex_joint",    "wrist_roll_joint"};

// Enough digits that text -> double -> text -> double is exact, so the MuJoCo model keeps the
// URDF's numbers to the last bit.
std::string Num(double value) {
  std::ostringstream out;
  out << std::setprecision(17) << value;
  return out.str();
}

std::string Vec3(double x, double y, double z) { return Num(x) + " " + Num(y) + " " + Num(z); }

std::string Quat(const Eigen::Quaterniond& q) {
  return Num(q.w()) + " " + Num(q.x()) + " " + Num(q.y()) + " " + Num(q.z());
}

Eigen::Isometry3d ToIsometry(const urdf::Pose& pose) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() << pose.position.x, pose.position.y, pose.position.z;
  t.linear() =
      Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
          .normalized()
          .toRotationMatrix();
  return t;
}

void Require(bool ok, const std::string& field, double value, const std::string& expected) {
  if (!ok) {
    throw std::invalid_argument("RobotMjcfOptions." + field + ": expected " + expected + ", got " +
                                Num(value));
  }
}

// The value at which a non-arm joint is frozen.
double FrozenValue(const std::string& joint, const RobotMjcfOptions& options) {
  if (joint == "torso_lift_joint") return options.torso_lift_m;
  if (joint == "head_pan_joint") return options.head_pan_rad;
  if (joint == "head_tilt_joint") return options.head_tilt_rad;
  for (const char* side : {"l", "r"}) {
    const std::string p = std::string(side) + "_gripper_";
    if (joint == p + "l_finger_joint" || joint == p + "r_finger_joint" ||
        joint == p + "l_finger_tip_joint" || joint == p + "r_finger_tip_joint") {
      return std::asin(options.gripper_opening_m / (2.0 * kFingerLengthM));
    }
  }
  return 0.0;
}

class Generator {
 public:
  Generator(const urdf::ModelInterface& model, const std::string& source,
            const RobotMjcfOptions& options)
      : model_(model), source_(source), options_(options) {
    for (Arm arm : {Arm::kLeft, Arm::kRight}) {
      for (const std::string& name : ArmJointNames(arm)) arm_joints_.insert(name);
    }
  }

  RobotMjcf Generate() {
    CheckRequired();
    RobotMjcf out;
    std::ostringstream compiler;
    // The bounds give the URDF's massless frame links a little mass; they apply to every body
    // of the document, so boundinertia stays below what scene objects really have: a 7.5 mm,
    // 1.8 g ball has 4.0e-8 kg m^2, and the earlier 1e-6 made the PR-2's balls 25 times harder
    // to spin than the floating hands' (the tip-early pour then spilled 18 of 100 balls with the
    // arm and 50 with floating hands). URDF inertias are all >= 8.4e-6.
    compiler << "<compiler angle=\"radian\" balanceinertia=\"true\" boundmass=\"0.001\" "
                "boundinertia=\"1e-9\" fusestatic=\"false\" inertiafromgeom=\"auto\"/>\n"
             << "<option timestep=\"" << Num(options_.timestep_s)
             << "\" solver=\"CG\" integrator=\"Euler\" gravity=\"0 0 -9.81\"/>\n"
             << "<size njmax=\"" << options_.njmax << "\" nconmax=\"" << options_.nconmax
             << "\" nuserdata=\"" << kArmControllerUserdata << "\"/>\n";
    out.compiler_and_options = compiler.str();

    std::ostringstream defaults;
    defaults << "<default>\n  <geom solref=\"0.005 1\"/>\n"
             << "  <default class=\"pr2_visual\"><geom contype=\"0\" conaffinity=\"0\" "
                "group=\"1\"/></default>\n"
             << "  <default class=\"pr2_collision\"><geom contype=\"2\" conaffinity=\"1\" "
                "group=\"3\" rgba=\"0.4 0.6 0.8 0.3\"/></default>\n</default>\n<asset>\n";
    for (const auto& [name, material] : model_.materials_) {
      defaults << "  <material name=\"" << name << "\" rgba=\"" << Num(material->color.r) << " "
               << Num(material->color.g) << " " << Num(material->color.b) << " "
               << Num(material->color.a) << "\"/>\n";
    }
    defaults << "</asset>\n";
    out.defaults_and_assets = defaults.str();

    const urdf::LinkConstSharedPtr root = model_.getRoot();
    Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
    base.translation() << options_.base_position_m[0], options_.base_position_m[1],
        options_.base_position_m[2];
    base.linear() =
        Eigen::AngleAxisd(options_.base_yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    std::ostringstream body;
    EmitBody(*root, base, nullptr, 0, body);
    out.worldbody = body.str();

    std::ostringstream actuators;
    for (Arm arm : {Arm::kLeft, Arm::kRight}) {
      for (const std::string& name : ArmJointNames(arm)) {
        const urdf::Joint& joint = *model_.getJoint(name);
        // Torque motors: the arm controller (sim/robot/arm_controller.h) computes the torques.
        // The URDF's effort limit is the ctrl range, so MuJoCo never applies more.
        const double effort = joint.limits ? joint.limits->effort : 0.0;
        if (!(effort > 0.0)) Fail("arm joint '" + name + "' has no positive effort limit");
        actuators << "<motor name=\"" << name << "\" joint=\"" << name
                  << "\" gear=\"1\" ctrllimited=\"true\" ctrlrange=\"" << Num(-effort) << " "
                  << Num(effort) << "\"";
        actuators << "/>\n";
      }
    }
    out.actuators = actuators.str();
    return out;
  }

 private:
  [[noreturn]] void Fail(const std::string& reason) const {
    throw std::runtime_error(source_ + ": " + reason);
  }

  void CheckRequired() const {
    if (!model_.getRoot()) Fail("the URDF has no root link");
    for (Arm arm : {Arm::kLeft, Arm::kRight}) {
      const std::string p = ArmPrefix(arm);
      for (const std::string& name : ArmJointNames(arm)) {
        const urdf::JointConstSharedPtr joint = model_.getJoint(name);
        if (!joint) Fail("required arm joint '" + name + "' is missing");
        if (joint->type != urdf::Joint::REVOLUTE && joint->type != urdf::Joint::CONTINUOUS) {
          Fail("arm joint '" + name + "' must be revolute or continuous");
        }
        if (joint->type == urdf::Joint::REVOLUTE &&
            (!joint->limits || !(joint->limits->lower < joint->limits->upper))) {
          Fail("revolute arm joint '" + name + "' needs limits with lower < upper");
        }
      }
      for (const std::string& link : {p + "_gripper_tool_frame", p + "_gripper_palm_link"}) {
        if (!model_.getLink(link)) Fail("required link '" + link + "' is missing");
      }
    }
    for (const char* link : {kTorsoBody, "wide_stereo_optical_frame"}) {
      if (!model_.getLink(link)) Fail(std::string("required link '") + link + "' is missing");
    }
    for (const auto& [link, text] : options_.attachments) {
      if (!model_.getLink(link)) {
        throw std::invalid_argument("RobotMjcfOptions.attachments: link '" + link + "' is not in " +
                                    source_);
      }
    }
    // Frozen values must respect the URDF limits of their joints.
    const std::map<std::string, std::pair<std::string, double>> frozen = {
        {"torso_lift_joint", {"torso_lift_m", options_.torso_lift_m}},
        {"head_pan_joint", {"head_pan_rad", options_.head_pan_rad}},
        {"head_tilt_joint", {"head_tilt_rad", options_.head_tilt_rad}}};
    for (const auto& [name, field] : frozen) {
      const urdf::JointConstSharedPtr joint = model_.getJoint(name);
      if (!joint) Fail("required joint '" + name + "' is missing");
      if (joint->limits && joint->type != urdf::Joint::CONTINUOUS) {
        Require(field.second >= joint->limits->lower && field.second <= joint->limits->upper,
                field.first, field.second,
                "a value within the limits of " + name + " [" + Num(joint->limits->lower) + ", " +
                    Num(joint->limits->upper) + "]");
      }
    }
  }

  void EmitGeoms(const urdf::Link& link, int indent, std::ostream& out) const {
    const std::string pad(indent, ' ');
    auto emit = [&](const urdf::Geometry& geometry, const urdf::Pose& origin,
                    const std::string& cls, const std::string& material) {
      const Eigen::Isometry3d t = ToIsometry(origin);
      out << pad << "<geom class=\"" << cls << "\"";
      switch (geometry.type) {
        case urdf::Geometry::BOX: {
          const auto& box = static_cast<const urdf::Box&>(geometry);
          out << " type=\"box\" size=\"" << Vec3(box.dim.x / 2, box.dim.y / 2, box.dim.z / 2)
              << "\"";
          break;
        }
        case urdf::Geometry::CYLINDER: {
          const auto& c = static_cast<const urdf::Cylinder&>(geometry);
          out << " type=\"cylinder\" size=\"" << Num(c.radius) << " " << Num(c.length / 2) << "\"";
          break;
        }
        case urdf::Geometry::SPHERE: {
          const auto& s = static_cast<const urdf::Sphere&>(geometry);
          out << " type=\"sphere\" size=\"" << Num(s.radius) << "\"";
          break;
        }
        default:
          Fail("link '" + link.name +
               "' uses a mesh; the PR-2 model must use boxes, cylinders or spheres");
      }
      out << " pos=\"" << Vec3(t.translation().x(), t.translation().y(), t.translation().z())
          << "\" quat=\"" << Quat(Eigen::Quaterniond(t.linear())) << "\"";
      if (!material.empty() && model_.materials_.count(material) != 0) {
        out << " material=\"" << material << "\"";
      }
      out << "/>\n";
    };
    for (const auto& visual : link.visual_array) {
      if (visual->geometry)
        emit(*visual->geometry, visual->origin, "pr2_visual", visual->material_name);
    }
    for (const auto& collision : link.collision_array) {
      if (collision->geometry) emit(*collision->geometry, collision->origin, "pr2_collision", "");
    }
  }

  void EmitInertial(const urdf::Link& link, int indent, std::ostream& out) const {
    if (!link.inertial) return;
    const urdf::Inertial& in = *link.inertial;
    const Eigen::Isometry3d t = ToIsometry(in.origin);
    Eigen::Matrix3d inertia;
    inertia << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    // URDF gives the inertia in the inertial frame; MuJoCo's fullinertia is taken in the body
    // frame here (no quat), so rotate it over.
    const Eigen::Matrix3d r = t.linear();
    inertia = r * inertia * r.transpose();
    out << std::string(indent, ' ') << "<inertial pos=\""
        << Vec3(t.translation().x(), t.translation().y(), t.translation().z()) << "\" mass=\""
        << Num(in.mass) << "\" fullinertia=\"" << Num(inertia(0, 0)) << " " << Num(inertia(1, 1))
        << " " << Num(inertia(2, 2)) << " " << Num(inertia(0, 1)) << " " << Num(inertia(0, 2))
        << " " << Num(inertia(1, 2)) << "\"/>\n";
  }

  // `placement`: the body's pose in its parent body; `joint`: the URDF joint into this link
  // (nullptr for the root).
  void EmitBody(const urdf::Link& link, const Eigen::Isometry3d& placement,
                const urdf::Joint* joint, int indent, std::ostream& out) const {
    const std::string pad(indent, ' ');
    out << pad << "<body name=\"" << link.name << "\" pos=\""
        << Vec3(placement.translation().x(), placement.translation().y(),
                placement.translation().z())
        << "\" quat=\"" << Quat(Eigen::Quaterniond(placement.linear())) << "\">\n";
    EmitInertial(link, indent + 2, out);
    if (joint != nullptr && arm_joints_.count(joint->name) != 0) {
      const double damping =
          (joint->dynamics ? joint->dynamics->damping : 0.0) + options_.arm_extra_damping;
      out << pad << "  <joint name=\"" << joint->name << "\" type=\"hinge\" axis=\""
          << Vec3(joint->axis.x, joint->axis.y, joint->axis.z) << "\"";
      if (joint->type == urdf::Joint::CONTINUOUS) {
        out << " limited=\"false\"";
      } else {
        out << " limited=\"true\" range=\"" << Num(joint->limits->lower) << " "
            << Num(joint->limits->upper) << "\"";
      }
      out << " damping=\"" << Num(damping) << "\" armature=\"" << Num(options_.arm_armature)
          << "\"/>\n";
    }
    EmitGeoms(link, indent + 2, out);
    for (Arm arm : {Arm::kLeft, Arm::kRight}) {
      if (link.name == std::string(ArmPrefix(arm)) + "_gripper_tool_frame") {
        out << pad << "  <site name=\"" << ToolSiteName(arm)
            << "\" pos=\"0 0 0\" size=\"0.01\" rgba=\"1 0.5 0 1\" group=\"2\"/>\n";
      }
    }
    if (link.name == "wide_stereo_optical_frame") {
      out << pad << "  <camera name=\"" << kHeadCamera
          << "\" pos=\"0 0 0\" quat=\"0 1 0 0\" fovy=\"60\"/>\n";
    }
    const auto attachment = options_.attachments.find(link.name);
    if (attachment != options_.attachments.end()) out << attachment->second << "\n";
    for (const auto& child_joint : link.child_joints) {
      const urdf::LinkConstSharedPtr child = model_.getLink(child_joint->child_link_name);
      if (!child) Fail("joint '" + child_joint->name + "' names a missing child link");
      Eigen::Isometry3d t = ToIsometry(child_joint->parent_to_joint_origin_transform);
      if (arm_joints_.count(child_joint->name) == 0) {
        const double value = FrozenValue(child_joint->name, options_);
        const Eigen::Vector3d axis(child_joint->axis.x, child_joint->axis.y, child_joint->axis.z);
        if (value != 0.0) {
          if (child_joint->type == urdf::Joint::PRISMATIC) {
            t.translate(value * axis);
          } else if (child_joint->type == urdf::Joint::REVOLUTE ||
                     child_joint->type == urdf::Joint::CONTINUOUS) {
            t.rotate(Eigen::AngleAxisd(value, axis.normalized()));
          }
        }
      }
      EmitBody(*child, t, child_joint.get(), indent + 2, out);
    }
    out << pad << "</body>\n";
  }

  const urdf::ModelInterface& model_;
  const std::string source_;
  const RobotMjcfOptions& options_;
  std::set<std::string> arm_joints_;
};

}  // namespace

const char* ArmPrefix(Arm arm) { return arm == Arm::kLeft ? "l" : "r"; }

std::array<std::string, 7> ArmJointNames(Arm arm) {
  std::array<std::string, 7> names;
  for (std::size_t i = 0; i < names.size(); ++i) {
    names[i] = std::string(ArmPrefix(arm)) + "_" + kArmJointSuffixes[i];
  }
  return names;
}

std::string ToolSiteName(Arm arm) { return std::string(ArmPrefix(arm)) + "_tool"; }

void RobotMjcfOptions::Validate() const {
  if (urdf_path.empty()) {
    throw std::invalid_argument("RobotMjcfOptions.urdf_path: expected a file path, got \"\"");
  }
  Require(std::isfinite(torso_lift_m) && torso_lift_m >= 0.0 && torso_lift_m <= 0.33,
          "torso_lift_m", torso_lift_m, "a value in [0, 0.33] m");
  Require(std::isfinite(head_pan_rad), "head_pan_rad", head_pan_rad, "a finite angle");
  Require(std::isfinite(head_tilt_rad), "head_tilt_rad", head_tilt_rad, "a finite angle");
  Require(std::isfinite(gripper_opening_m) && gripper_opening_m >= 0.0 && gripper_opening_m <= 0.09,
          "gripper_opening_m", gripper_opening_m, "a value in [0, 0.09] m");
  Require(std::isfinite(arm_extra_damping) && arm_extra_damping >= 0.0, "arm_extra_damping",
          arm_extra_damping, "a value >= 0");
  Require(std::isfinite(arm_armature) && arm_armature >= 0.0, "arm_armature", arm_armature,
          "a value >= 0");
  Require(std::isfinite(timestep_s) && timestep_s > 0.0, "timestep_s", timestep_s, "a value > 0");
  Require(njmax > 0, "njmax", njmax, "a value > 0");
  Require(nconmax > 0, "nconmax", nconmax, "a value > 0");
  for (std::size_t i = 0; i < 3; ++i) {
    Require(std::isfinite(base_position_m[i]), "base_position_m[" + std::to_string(i) + "]",
            base_position_m[i], "a finite coordinate");
  }
  Require(std::isfinite(base_yaw_rad), "base_yaw_rad", base_yaw_rad, "a finite angle");
}

RobotMjcf GeneratePr2MjcfFromString(const std::string& urdf_text, const std::string& source,
                                    const RobotMjcfOptions& options) {
  options.Validate();
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(urdf_text);
  if (!model) {
    throw std::runtime_error(source +
                             ": not a valid URDF (urdfdom rejected it; its log above says why)");
  }
  return Generator(*model, source, options).Generate();
}

RobotMjcf GeneratePr2Mjcf(const RobotMjcfOptions& options) {
  options.Validate();
  std::ifstream in(options.urdf_path, std::ios::binary);
  if (!in) {
    throw std::runtime_error(options.urdf_path + ": cannot open the URDF file");
  }
  std::ostringstream text;
  text << in.rdbuf();
  return GeneratePr2MjcfFromString(text.str(), options.urdf_path, options);
}

std::string AssembleMjcf(const RobotMjcf& robot, const std::string& model_name,
                         const std::string& scene_assets, const std::string& scene_worldbody) {
  std::ostringstream out;
  out << "<mujoco model=\"" << model_name << "\">\n"
      << robot.compiler_and_options << robot.defaults_and_assets;
  if (!scene_assets.empty()) out << "<asset>\n" << scene_assets << "\n</asset>\n";
  out << "<worldbody>\n"
      << robot.worldbody << scene_worldbody << "\n</worldbody>\n"
      << "<actuator>\n"
      << robot.actuators << "</actuator>\n";
  if (!robot.contact.empty()) out << "<contact>\n" << robot.contact << "</contact>\n";
  out << "</mujoco>\n";
  return out.str();
}

std::string StandalonePr2Mjcf(const RobotMjcfOptions& options) {
  const RobotMjcf robot = GeneratePr2Mjcf(options);
  return AssembleMjcf(
      robot, "pr2", "",
      "<light name=\"top\" pos=\"0 0 3\" dir=\"0 0 -1\" directional=\"true\"/>\n"
      "<geom name=\"floor\" type=\"plane\" size=\"3 3 0.1\" rgba=\"0.8 0.8 0.8 1\"/>");
}

}  // namespace ltldmp::sim
