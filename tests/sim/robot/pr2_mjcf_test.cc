#include "sim/robot/pr2_mjcf.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>

#include "sim/mujoco_model.h"

namespace ltldmp::sim {
namespace {

using ::testing::HasSubstr;

constexpr double kPi = 3.14159265358979323846;
const std::string kReferenceUrdf = LTLDMP_REFERENCE_DIR "/pr2.urdf";

// Independent forward kinematics over urdfdom's parsed joints: the pose of `tip` in `base`,
// walking parent joints up from the tip, with joint values from `q` (0 for joints not in it).
Eigen::Isometry3d ChainPose(const urdf::ModelInterface& model, const std::string& base,
                            const std::string& tip, const std::map<std::string, double>& q) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  urdf::LinkConstSharedPtr link = model.getLink(tip);
  while (link && link->name != base) {
    const urdf::JointSharedPtr joint = link->parent_joint;
    if (!joint) throw std::runtime_error(tip + " is not below " + base);
    const urdf::Pose& origin = joint->parent_to_joint_origin_transform;
    Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
    step.translation() << origin.position.x, origin.position.y, origin.position.z;
    step.linear() = Eigen::Quaterniond(origin.rotation.w, origin.rotation.x, origin.rotation.y,
                                       origin.rotation.z)
                        .toRotationMatrix();
    const auto value = q.find(joint->name);
    const double v = value == q.end() ? 0.0 : value->second;
    const Eigen::Vector3d axis(joint->axis.x, joint->axis.y, joint->axis.z);
    if (joint->type == urdf::Joint::REVOLUTE || joint->type == urdf::Joint::CONTINUOUS) {
      step.rotate(Eigen::AngleAxisd(v, axis));
    } else if (joint->type == urdf::Joint::PRISMATIC) {
      step.translate(v * axis);
    }
    pose = step * pose;
    link = model.getLink(joint->parent_link_name);
  }
  if (!link) throw std::runtime_error(tip + " is not below " + base);
  return pose;
}

Eigen::Isometry3d Frame(const mjtNum* pos, const mjtNum* mat) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() << pos[0], pos[1], pos[2];
  t.linear() = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(mat);
  return t;
}

// Rotation angle between two rotations, accurate near zero (asin of the skew part).
double AngleBetween(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  const Eigen::Matrix3d d = a.transpose() * b;
  const Eigen::Vector3d skew(d(2, 1) - d(1, 2), d(0, 2) - d(2, 0), d(1, 0) - d(0, 1));
  const double s = 0.5 * skew.norm();
  const double c = 0.5 * (d.trace() - 1.0);
  return std::atan2(s, c);
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(Pr2Mjcf, StandaloneModelCompilesWithFourteenArmJointsAndNoWarnings) {
  const MjModelPtr model = LoadMjcfString(StandalonePr2Mjcf(RobotMjcfOptions()), "pr2");
  EXPECT_EQ(model->nq, 14);
  EXPECT_EQ(model->nv, 14);
  EXPECT_EQ(model->nu, 14);
  for (Arm arm : {Arm::kLeft, Arm::kRight}) {
    for (const std::string& name : ArmJointNames(arm)) {
      EXPECT_GE(mj_name2id(model.get(), mjOBJ_JOINT, name.c_str()), 0) << name;
      EXPECT_GE(mj_name2id(model.get(), mjOBJ_ACTUATOR, name.c_str()), 0) << name;
    }
    EXPECT_GE(mj_name2id(model.get(), mjOBJ_SITE, ToolSiteName(arm).c_str()), 0);
  }
  EXPECT_GE(mj_name2id(model.get(), mjOBJ_CAMERA, kHeadCamera), 0);
  EXPECT_EQ(model->opt.solver, mjSOL_CG);
  const MjDataPtr data = MakeData(*model);
  for (int i = 0; i < 500; ++i) mj_step(model.get(), data.get());
  EXPECT_EQ(DescribeWarnings(*data), "");
  // The robot's collision geoms never touch each other.
  for (int i = 0; i < data->ncon; ++i) {
    const int b1 = model->geom_bodyid[data->contact[i].geom1];
    const int b2 = model->geom_bodyid[data->contact[i].geom2];
    EXPECT_TRUE(b1 == 0 || b2 == 0) << "self contact between bodies " << b1 << " and " << b2;
  }
}

TEST(Pr2Mjcf, ContinuousArmJointsAreUnlimitedAndRevoluteOnesKeepUrdfLimits) {
  const MjModelPtr model = LoadMjcfString(StandalonePr2Mjcf(RobotMjcfOptions()), "pr2");
  const int roll = mj_name2id(model.get(), mjOBJ_JOINT, "l_forearm_roll_joint");
  EXPECT_EQ(model->jnt_limited[roll], 0);
  const int elbow = mj_name2id(model.get(), mjOBJ_JOINT, "l_elbow_flex_joint");
  EXPECT_EQ(model->jnt_limited[elbow], 1);
  EXPECT_DOUBLE_EQ(model->jnt_range[2 * elbow], -2.3213);
  EXPECT_DOUBLE_EQ(model->jnt_range[2 * elbow + 1], 0.0);
}

TEST(Pr2Mjcf, ToolFramesMatchTheReferenceUrdfAtRandomJointAngles) {
  std::ifstream probe(kReferenceUrdf);
  ASSERT_TRUE(probe.good()) << "the reference URDF is missing: expected it at " << kReferenceUrdf;
  const urdf::ModelInterfaceSharedPtr reference = urdf::parseURDF(ReadFile(kReferenceUrdf));
  ASSERT_TRUE(reference) << "urdfdom could not parse " << kReferenceUrdf;

  const MjModelPtr model = LoadMjcfString(StandalonePr2Mjcf(RobotMjcfOptions()), "pr2");
  const MjDataPtr data = MakeData(*model);
  const int torso = mj_name2id(model.get(), mjOBJ_BODY, kTorsoBody);
  std::mt19937 rng(20260604);
  constexpr int kTrials = 100;
  double worst_position = 0.0, worst_angle = 0.0;
  for (int trial = 0; trial < kTrials; ++trial) {
    std::map<std::string, double> q;
    for (Arm arm : {Arm::kLeft, Arm::kRight}) {
      for (const std::string& name : ArmJointNames(arm)) {
        const urdf::JointConstSharedPtr joint = reference->getJoint(name);
        ASSERT_TRUE(joint) << name;
        const bool limited = joint->type == urdf::Joint::REVOLUTE;
        std::uniform_real_distribution<double> u(limited ? joint->limits->lower : -kPi,
                                                 limited ? joint->limits->upper : kPi);
        q[name] = u(rng);
        const int id = mj_name2id(model.get(), mjOBJ_JOINT, name.c_str());
        data->qpos[model->jnt_qposadr[id]] = q[name];
      }
    }
    mj_kinematics(model.get(), data.get());
    const Eigen::Isometry3d torso_frame = Frame(data->xpos + 3 * torso, data->xmat + 9 * torso);
    for (Arm arm : {Arm::kLeft, Arm::kRight}) {
      const std::string tip = std::string(ArmPrefix(arm)) + "_gripper_tool_frame";
      const Eigen::Isometry3d expected = ChainPose(*reference, "torso_lift_link", tip, q);
      const int site = mj_name2id(model.get(), mjOBJ_SITE, ToolSiteName(arm).c_str());
      const Eigen::Isometry3d got =
          torso_frame.inverse() * Frame(data->site_xpos + 3 * site, data->site_xmat + 9 * site);
      const double position = (got.translation() - expected.translation()).norm();
      const double angle = AngleBetween(got.linear(), expected.linear());
      worst_position = std::max(worst_position, position);
      worst_angle = std::max(worst_angle, angle);
      EXPECT_LT(position, 1e-9) << tip << " trial " << trial;
      EXPECT_LT(angle, 1e-9) << tip << " trial " << trial;
    }
  }
  std::ostringstream worst;
  worst << std::scientific << worst_position << " m, " << worst_angle << " rad";
  RecordProperty("worst_error", worst.str());
}

TEST(Pr2Mjcf, HeadCameraIsTheOpticalFrameTurnedToLookAlongMinusZ) {
  const urdf::ModelInterfaceSharedPtr reference = urdf::parseURDF(ReadFile(kReferenceUrdf));
  ASSERT_TRUE(reference) << "the reference URDF is missing or invalid: " << kReferenceUrdf;
  RobotMjcfOptions options;
  options.head_pan_rad = 0.3;
  options.head_tilt_rad = 0.5;
  const MjModelPtr model = LoadMjcfString(StandalonePr2Mjcf(options), "pr2");
  const MjDataPtr data = MakeData(*model);
  mj_forward(model.get(), data.get());  // cameras are placed by mj_camlight
  const int torso = mj_name2id(model.get(), mjOBJ_BODY, kTorsoBody);
  const int camera = mj_name2id(model.get(), mjOBJ_CAMERA, kHeadCamera);
  const Eigen::Isometry3d got = Frame(data->xpos + 3 * torso, data->xmat + 9 * torso).inverse() *
                                Frame(data->cam_xpos + 3 * camera, data->cam_xmat + 9 * camera);
  const Eigen::Isometry3d optical =
      ChainPose(*reference, "torso_lift_link", "wide_stereo_optical_frame",
                {{"head_pan_joint", 0.3}, {"head_tilt_joint", 0.5}});
  EXPECT_LT((got.translation() - optical.translation()).norm(), 1e-9);
  // The camera looks along -z: that must be the optical frame's +z (its viewing direction).
  EXPECT_LT((-got.linear().col(2) - optical.linear().col(2)).norm(), 1e-9);
  // Camera y is up in the image, optical y is down.
  EXPECT_LT((got.linear().col(1) + optical.linear().col(1)).norm(), 1e-9);
  EXPECT_LT((got.linear().col(0) - optical.linear().col(0)).norm(), 1e-9);
}

TEST(Pr2Mjcf, DefaultHeadLooksDownAtTheWorkspaceInFront) {
  const MjModelPtr model = LoadMjcfString(StandalonePr2Mjcf(RobotMjcfOptions()), "pr2");
  const MjDataPtr data = MakeData(*model);
  mj_forward(model.get(), data.get());
  const int camera = mj_name2id(model.get(), mjOBJ_CAMERA, kHeadCamera);
  const Eigen::Vector3d view(-data->cam_xmat[9 * camera + 2], -data->cam_xmat[9 * camera + 5],
                             -data->cam_xmat[9 * camera + 8]);
  EXPECT_GT(view.x(), 0.5);   // forward
  EXPECT_LT(view.z(), -0.3);  // and down
}

TEST(Pr2Mjcf, GripperOpeningSpreadsTheFingerTips) {
  auto tip_gap = [](double opening) {
    RobotMjcfOptions options;
    options.gripper_opening_m = opening;
    const MjModelPtr model = LoadMjcfString(StandalonePr2Mjcf(options), "pr2");
    const MjDataPtr data = MakeData(*model);
    mj_kinematics(model.get(), data.get());
    const int a = mj_name2id(model.get(), mjOBJ_BODY, "l_gripper_l_finger_tip_link");
    const int b = mj_name2id(model.get(), mjOBJ_BODY, "l_gripper_r_finger_tip_link");
    return std::abs(data->xpos[3 * a + 1] - data->xpos[3 * b + 1]);
  };
  EXPECT_NEAR(tip_gap(0.08) - tip_gap(0.0), 0.08, 2e-3);
}

TEST(Pr2Mjcf, AttachmentsAreInsertedIntoTheNamedLinkBody) {
  RobotMjcfOptions options;
  options.attachments["l_gripper_palm_link"] =
      "<body name=\"held_cup\" pos=\"0.15 0 0\"><geom type=\"sphere\" size=\"0.03\" "
      "mass=\"0.1\"/></body>";
  const MjModelPtr model = LoadMjcfString(StandalonePr2Mjcf(options), "pr2");
  const int cup = mj_name2id(model.get(), mjOBJ_BODY, "held_cup");
  ASSERT_GE(cup, 0);
  EXPECT_EQ(model->body_parentid[cup], mj_name2id(model.get(), mjOBJ_BODY, "l_gripper_palm_link"));
}

TEST(Pr2Mjcf, AssembledSceneKeepsTheRobotAndTheSceneParts) {
  const RobotMjcf robot = GeneratePr2Mjcf(RobotMjcfOptions());
  const std::string xml = AssembleMjcf(robot, "scene", "<material name=\"wood\"/>",
                                       "<geom name=\"table\" type=\"box\" size=\"0.3 0.3 0.02\" "
                                       "pos=\"0.8 0 0.7\" material=\"wood\"/>");
  const MjModelPtr model = LoadMjcfString(xml, "scene");
  EXPECT_GE(mj_name2id(model.get(), mjOBJ_GEOM, "table"), 0);
  EXPECT_EQ(model->nu, 14);
}

TEST(Pr2Mjcf, MissingUrdfFileIsReportedWithItsPath) {
  RobotMjcfOptions options;
  options.urdf_path = "/nonexistent/dir/pr2.urdf";
  try {
    GeneratePr2Mjcf(options);
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/dir/pr2.urdf"));
    EXPECT_THAT(e.what(), HasSubstr("cannot open"));
  }
}

TEST(Pr2Mjcf, MalformedUrdfTextIsReportedWithItsSource) {
  try {
    GeneratePr2MjcfFromString("<robot name=\"x\"><link name=", "broken.urdf", RobotMjcfOptions());
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("broken.urdf: not a valid URDF"));
  }
}

TEST(Pr2Mjcf, UrdfWithoutTheArmsNamesTheMissingJoint) {
  try {
    GeneratePr2MjcfFromString("<robot name=\"x\"><link name=\"base_link\"/></robot>", "tiny.urdf",
                              RobotMjcfOptions());
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(),
                HasSubstr("tiny.urdf: required arm joint 'l_shoulder_pan_joint' is missing"));
  }
}

TEST(Pr2Mjcf, UrdfWithoutTheToolFrameNamesTheMissingLink) {
  std::string text = ReadFile(RobotMjcfOptions().urdf_path);
  // Rename the link and its joint's child so the URDF stays consistent but lacks the frame.
  for (std::size_t at = text.find("\"l_gripper_tool_frame\""); at != std::string::npos;
       at = text.find("\"l_gripper_tool_frame\"")) {
    text.replace(at, 22, "\"l_gripper_tool_other\"");
  }
  try {
    GeneratePr2MjcfFromString(text, "edited.urdf", RobotMjcfOptions());
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("edited.urdf: required link 'l_gripper_tool_frame'"));
  }
}

TEST(Pr2Mjcf, BadOptionsNameTheField) {
  RobotMjcfOptions options;
  options.torso_lift_m = 0.5;
  EXPECT_THAT([&] { options.Validate(); },
              ::testing::ThrowsMessage<std::invalid_argument>(
                  HasSubstr("RobotMjcfOptions.torso_lift_m: expected a value in [0, 0.33] m, "
                            "got 0.5")));
  options = RobotMjcfOptions();
  options.head_tilt_rad = 2.0;
  EXPECT_THAT([&] { GeneratePr2Mjcf(options); },
              ::testing::ThrowsMessage<std::invalid_argument>(
                  HasSubstr("RobotMjcfOptions.head_tilt_rad: expected a value within the "
                            "limits of head_tilt_joint")));
  options = RobotMjcfOptions();
  options.attachments["no_such_link"] = "<body/>";
  EXPECT_THAT([&] { GeneratePr2Mjcf(options); },
              ::testing::ThrowsMessage<std::invalid_argument>(
                  HasSubstr("RobotMjcfOptions.attachments: link 'no_such_link'")));
}

}  // namespace
}  // namespace ltldmp::sim
