#include "sim/robot/pr2_mjcf.h"

#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "base/input_error.h"
#include "sim/data_dir.h"
#include "sim/mjcf_writer.h"

namespace ltldmp::sim {
namespace {

constexpr double kFingerLengthM = 0.09137;  // l_gripper_l_finger_tip_joint origin x in the URDF
constexpr std::array<const char*, 7> kArmJointSuffixes = {
    "shoulder_pan_joint", "shoulder_lift_joint", "upper_arm_roll_joint", "elbow_flex_joint",
    "forearm_roll_joint", "wrist_flex_joint",    "wrist_roll_joint"};

// Numbers in messages as in the model: every digit (kExactDigits).
std::string Num(double value) { return MjcfNumber(value); }

// The defaults every generated document starts with: a top-level contact solref and the
// classes of the robot's visual and collision geoms.
constexpr char kDefaults[] =
    "<default>\n  <geom solref=\"0.005 1\"/>\n"
    "  <default class=\"pr2_visual\"><geom contype=\"0\" conaffinity=\"0\" "
    "group=\"1\"/></default>\n"
    "  <default class=\"pr2_collision\"><geom contype=\"2\" conaffinity=\"1\" "
    "group=\"3\" rgba=\"0.4 0.6 0.8 0.3\"/></default>\n</default>\n";

// The URDF's numbers are written exactly (kExactDigits), so the MuJoCo model keeps them to the
// last bit; children are indented 2 spaces.
constexpr int kIndent = 2;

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
    throw base::InputError("RobotMjcfOptions." + field + ": expected " + expected + ", got " +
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
    // The bounds give the URDF's massless frame links a little mass; they apply to every body
    // of the document, so boundinertia stays below what scene objects really have: a 7.5 mm,
    // 1.8 g ball has 4.0e-8 kg m^2, and a bound of 1e-6 makes the PR-2's balls 25 times harder
    // to spin than the floating hands' (the tip-early pour then spills 18 of 100 balls with the
    // arm and 50 with floating hands). URDF inertias are all >= 8.4e-6.
    out.compiler_and_options = MjcfText({MjcfElement("compiler")
                                             .Set("angle", "radian")
                                             .Set("balanceinertia", "true")
                                             .Set("boundmass", "0.001")
                                             .Set("boundinertia", "1e-9")
                                             .Set("fusestatic", "false")
                                             .Set("inertiafromgeom", "auto"),
                                         MjcfElement("option")
                                             .Set("timestep", options_.timestep_s)
                                             .Set("solver", "CG")
                                             .Set("integrator", "Euler")
                                             .Set("gravity", "0 0 -9.81"),
                                         MjcfElement("size")
                                             .Set("njmax", options_.njmax)
                                             .Set("nconmax", options_.nconmax)
                                             .Set("nuserdata", kArmControllerUserdata)
                                             .Set("nuser_jnt", kJointUserSize)});

    MjcfElement asset("asset");
    for (const auto& [name, material] : model_.materials_) {
      asset.Add(MjcfElement("material")
                    .Set("name", name)
                    .Set("rgba", {material->color.r, material->color.g, material->color.b,
                                  material->color.a}));
    }
    out.defaults_and_assets = kDefaults + asset.Text(kIndent);

    const urdf::LinkConstSharedPtr root = model_.getRoot();
    Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
    base.translation() << options_.base_position_m[0], options_.base_position_m[1],
        options_.base_position_m[2];
    base.linear() =
        Eigen::AngleAxisd(options_.base_yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    out.worldbody = Body(*root, base, nullptr).Text(kIndent);

    std::vector<MjcfElement> actuators;
    for (Arm arm : {Arm::kLeft, Arm::kRight}) {
      for (const std::string& name : ArmJointNames(arm)) {
        const urdf::Joint& joint = *model_.getJoint(name);
        // Torque motors: the arm controller (sim/robot/arm_controller.h) computes the torques.
        // The URDF's effort limit is the ctrl range, so MuJoCo never applies more.
        const double effort = joint.limits ? joint.limits->effort : 0.0;
        if (!(effort > 0.0)) Fail("arm joint '" + name + "' has no positive effort limit");
        actuators.push_back(MjcfElement("motor")
                                .Set("name", name)
                                .Set("joint", name)
                                .Set("gear", "1")
                                .Set("ctrllimited", "true")
                                .Set("ctrlrange", {-effort, effort}));
      }
    }
    out.actuators = MjcfText(actuators);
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
        throw base::InputError("RobotMjcfOptions.attachments: link '" + link + "' is not in " +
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

  // The visual and collision geoms of a link.
  void AddGeoms(const urdf::Link& link, MjcfElement& body) const {
    auto add = [&](const urdf::Geometry& geometry, const urdf::Pose& origin, const std::string& cls,
                   const std::string& material) {
      const Eigen::Isometry3d t = ToIsometry(origin);
      MjcfElement geom("geom");
      geom.Set("class", cls);
      switch (geometry.type) {
        case urdf::Geometry::BOX: {
          const auto& box = static_cast<const urdf::Box&>(geometry);
          geom.Set("type", "box").Set("size", {box.dim.x / 2, box.dim.y / 2, box.dim.z / 2});
          break;
        }
        case urdf::Geometry::CYLINDER: {
          const auto& c = static_cast<const urdf::Cylinder&>(geometry);
          geom.Set("type", "cylinder").Set("size", {c.radius, c.length / 2});
          break;
        }
        case urdf::Geometry::SPHERE: {
          const auto& s = static_cast<const urdf::Sphere&>(geometry);
          geom.Set("type", "sphere").Set("size", s.radius);
          break;
        }
        default:
          Fail("link '" + link.name +
               "' uses a mesh; the PR-2 model must use boxes, cylinders or spheres");
      }
      geom.Set("pos", Eigen::Vector3d(t.translation())).Set("quat", Eigen::Quaterniond(t.linear()));
      if (!material.empty() && model_.materials_.count(material) != 0) {
        geom.Set("material", material);
      }
      body.Add(std::move(geom));
    };
    for (const auto& visual : link.visual_array) {
      if (visual->geometry)
        add(*visual->geometry, visual->origin, "pr2_visual", visual->material_name);
    }
    for (const auto& collision : link.collision_array) {
      if (collision->geometry) add(*collision->geometry, collision->origin, "pr2_collision", "");
    }
  }

  void AddInertial(const urdf::Link& link, MjcfElement& body) const {
    if (!link.inertial) return;
    const urdf::Inertial& in = *link.inertial;
    const Eigen::Isometry3d t = ToIsometry(in.origin);
    Eigen::Matrix3d inertia;
    inertia << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    // URDF gives the inertia in the inertial frame; MuJoCo's fullinertia is taken in the body
    // frame here (no quat), so rotate it over.
    const Eigen::Matrix3d r = t.linear();
    inertia = r * inertia * r.transpose();
    body.Add(MjcfElement("inertial")
                 .Set("pos", Eigen::Vector3d(t.translation()))
                 .Set("mass", in.mass)
                 .Set("fullinertia", {inertia(0, 0), inertia(1, 1), inertia(2, 2), inertia(0, 1),
                                      inertia(0, 2), inertia(1, 2)}));
  }

  // The body of `link` and its subtree. `placement`: the body's pose in its parent body;
  // `joint`: the URDF joint into this link (nullptr for the root).
  MjcfElement Body(const urdf::Link& link, const Eigen::Isometry3d& placement,
                   const urdf::Joint* joint) const {
    MjcfElement body("body");
    body.Set("name", link.name)
        .Set("pos", Eigen::Vector3d(placement.translation()))
        .Set("quat", Eigen::Quaterniond(placement.linear()));
    AddInertial(link, body);
    if (joint != nullptr && arm_joints_.count(joint->name) != 0) {
      const double damping =
          (joint->dynamics ? joint->dynamics->damping : 0.0) + options_.arm_extra_damping;
      MjcfElement hinge("joint");
      hinge.Set("name", joint->name)
          .Set("type", "hinge")
          .Set("axis", {joint->axis.x, joint->axis.y, joint->axis.z});
      if (joint->type == urdf::Joint::CONTINUOUS) {
        hinge.Set("limited", "false");
      } else {
        hinge.Set("limited", "true").Set("range", {joint->limits->lower, joint->limits->upper});
      }
      hinge.Set("damping", damping).Set("armature", options_.arm_armature);
      // The URDF's velocity limit travels with the joint (jnt_user), so the retiming reads it
      // from the compiled model instead of the URDF again.
      const double velocity = joint->limits ? joint->limits->velocity : 0.0;
      if (!(velocity > 0.0)) Fail("arm joint '" + joint->name + "' has no positive velocity limit");
      hinge.Set("user", velocity);
      body.Add(std::move(hinge));
    }
    AddGeoms(link, body);
    for (Arm arm : {Arm::kLeft, Arm::kRight}) {
      if (link.name == std::string(ArmPrefix(arm)) + "_gripper_tool_frame") {
        body.Add(MjcfElement("site")
                     .Set("name", ToolSiteName(arm))
                     .Set("pos", "0 0 0")
                     .Set("size", "0.01")
                     .Set("rgba", "1 0.5 0 1")
                     .Set("group", "2"));
      }
    }
    if (link.name == "wide_stereo_optical_frame") {
      body.Add(MjcfElement("camera")
                   .Set("name", kHeadCamera)
                   .Set("pos", "0 0 0")
                   .Set("quat", "0 1 0 0")
                   .Set("fovy", "60"));
    }
    const auto attachment = options_.attachments.find(link.name);
    if (attachment != options_.attachments.end()) body.AddRaw(attachment->second + "\n");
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
      body.Add(Body(*child, t, child_joint.get()));
    }
    return body;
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

std::string DefaultPr2UrdfPath() { return (ModelsDir() / "pr2" / "pr2.urdf").string(); }

RobotMjcf GeneratePr2Mjcf(const RobotMjcfOptions& options) {
  options.Validate();
  const std::string path = options.urdf_path.empty() ? DefaultPr2UrdfPath() : options.urdf_path;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw std::runtime_error(path + ": cannot open the URDF file");
  }
  std::ostringstream text;
  text << in.rdbuf();
  return GeneratePr2MjcfFromString(text.str(), path, options);
}

std::string AssembleMjcf(const RobotMjcf& robot, const std::string& model_name,
                         const std::string& scene_assets, const std::string& scene_worldbody) {
  // The scene's parts are lines of their own, whether or not they end with a line break.
  auto lines = [](const std::string& text) {
    return text.empty() || text.back() == '\n' ? text : text + "\n";
  };
  MjcfElement doc("mujoco");
  doc.Set("model", model_name).AddRaw(robot.compiler_and_options + robot.defaults_and_assets);
  if (!scene_assets.empty()) doc.Add(MjcfElement("asset").AddRaw(lines(scene_assets)));
  doc.Add(MjcfElement("worldbody").AddRaw(robot.worldbody + lines(scene_worldbody)));
  doc.Add(MjcfElement("actuator").AddRaw(robot.actuators));
  if (!robot.contact.empty()) doc.Add(MjcfElement("contact").AddRaw(robot.contact));
  return doc.Text();
}

std::string StandalonePr2Mjcf(const RobotMjcfOptions& options) {
  const RobotMjcf robot = GeneratePr2Mjcf(options);
  return AssembleMjcf(robot, "pr2", "",
                      MjcfText({MjcfElement("light")
                                    .Set("name", "top")
                                    .Set("pos", "0 0 3")
                                    .Set("dir", "0 0 -1")
                                    .Set("directional", "true"),
                                MjcfElement("geom")
                                    .Set("name", "floor")
                                    .Set("type", "plane")
                                    .Set("size", "3 3 0.1")
                                    .Set("rgba", "0.8 0.8 0.8 1")}));
}

}  // namespace ltldmp::sim
