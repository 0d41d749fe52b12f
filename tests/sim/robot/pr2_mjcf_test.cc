#include "sim/robot/pr2_mjcf.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "base/input_error.h"
#include "sim/mujoco_model.h"

namespace ltldmp::sim {
namespace {

using ::testing::HasSubstr;

// Poses of the tool and camera frames computed once from the reference PR2 description and kept
// in the repository; fixtures/README.md says how they were made.
const std::string kFkFixture = LTLDMP_ROBOT_FIXTURES_DIR "/pr2_fk_reference.csv";
constexpr int kFixtureArmConfigs = 100;
constexpr int kFixtureHeadConfigs = 3;

// One row of the fixture: the pose of `frame` in torso_lift_link at joint values `q`.
struct FkReference {
  int config = 0;
  std::string frame;
  std::map<std::string, double> q;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
};

double ParseFixtureNumber(const std::string& text, int line) {
  double value = 0.0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end || !std::isfinite(value)) {
    throw std::runtime_error(kFkFixture + ":" + std::to_string(line) +
                             ": expected a finite number, got '" + text + "'");
  }
  return value;
}

// Reads the fixture: header "config,frame,<joint names...>,x,y,z,r00,...,r22" (rotation matrix
// row-major). Throws naming the file and line when it is missing or malformed, so the tests
// fail rather than pass over an empty list.
std::vector<FkReference> ReadFkFixture() {
  std::ifstream in(kFkFixture);
  if (!in) throw std::runtime_error("cannot open the FK fixture " + kFkFixture);
  auto split = [](const std::string& line) {
    std::vector<std::string> fields;
    std::istringstream stream(line);
    for (std::string field; std::getline(stream, field, ',');) fields.push_back(field);
    return fields;
  };
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> header = split(line);
  constexpr int kPoseColumns = 12;
  if (header.size() < 2 + kPoseColumns || header[0] != "config" || header[1] != "frame") {
    throw std::runtime_error(kFkFixture + ":1: unexpected header '" + line + "'");
  }
  const std::size_t joints_end = header.size() - kPoseColumns;
  std::vector<FkReference> rows;
  for (int number = 2; std::getline(in, line); ++number) {
    const std::vector<std::string> fields = split(line);
    if (fields.size() != header.size()) {
      throw std::runtime_error(kFkFixture + ":" + std::to_string(number) + ": expected " +
                               std::to_string(header.size()) + " fields, got " +
                               std::to_string(fields.size()));
    }
    FkReference row;
    row.config = static_cast<int>(ParseFixtureNumber(fields[0], number));
    row.frame = fields[1];
    for (std::size_t c = 2; c < joints_end; ++c) {
      row.q[header[c]] = ParseFixtureNumber(fields[c], number);
    }
    double pose[kPoseColumns];
    for (int k = 0; k < kPoseColumns; ++k) {
      pose[k] = ParseFixtureNumber(fields[joints_end + k], number);
    }
    row.pose.translation() << pose[0], pose[1], pose[2];
    row.pose.linear() = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(pose + 3);
    rows.push_back(std::move(row));
  }
  return rows;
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
  const std::vector<FkReference> fixture = ReadFkFixture();
  const MjModelPtr model = LoadMjcfString(StandalonePr2Mjcf(RobotMjcfOptions()), "pr2");
  const MjDataPtr data = MakeData(*model);
  const int torso = mj_name2id(model.get(), mjOBJ_BODY, kTorsoBody);
  std::set<int> configs;
  int compared = 0;
  double worst_position = 0.0, worst_angle = 0.0;
  for (const FkReference& row : fixture) {
    const bool left = row.frame == "l_gripper_tool_frame";
    if (!left && row.frame != "r_gripper_tool_frame") continue;
    for (Arm arm : {Arm::kLeft, Arm::kRight}) {
      for (const std::string& name : ArmJointNames(arm)) {
        const auto value = row.q.find(name);
        ASSERT_NE(value, row.q.end()) << "the FK fixture has no column " << name;
        const int id = mj_name2id(model.get(), mjOBJ_JOINT, name.c_str());
        data->qpos[model->jnt_qposadr[id]] = value->second;
      }
    }
    mj_kinematics(model.get(), data.get());
    const Eigen::Isometry3d torso_frame = Frame(data->xpos + 3 * torso, data->xmat + 9 * torso);
    const int site =
        mj_name2id(model.get(), mjOBJ_SITE, ToolSiteName(left ? Arm::kLeft : Arm::kRight).c_str());
    const Eigen::Isometry3d got =
        torso_frame.inverse() * Frame(data->site_xpos + 3 * site, data->site_xmat + 9 * site);
    const double position = (got.translation() - row.pose.translation()).norm();
    const double angle = AngleBetween(got.linear(), row.pose.linear());
    worst_position = std::max(worst_position, position);
    worst_angle = std::max(worst_angle, angle);
    EXPECT_LT(position, 1e-9) << row.frame << " config " << row.config;
    EXPECT_LT(angle, 1e-9) << row.frame << " config " << row.config;
    configs.insert(row.config);
    ++compared;
  }
  // A truncated fixture must fail, not compare fewer poses.
  EXPECT_EQ(configs.size(), static_cast<std::size_t>(kFixtureArmConfigs));
  EXPECT_EQ(compared, 2 * kFixtureArmConfigs);
  std::ostringstream worst;
  worst << std::scientific << worst_position << " m, " << worst_angle << " rad";
  RecordProperty("worst_error", worst.str());
}

TEST(Pr2Mjcf, HeadCameraIsTheOpticalFrameTurnedToLookAlongMinusZ) {
  int compared = 0;
  for (const FkReference& row : ReadFkFixture()) {
    if (row.frame != "wide_stereo_optical_frame") continue;
    RobotMjcfOptions options;
    options.head_pan_rad = row.q.at("head_pan_joint");
    options.head_tilt_rad = row.q.at("head_tilt_joint");
    SCOPED_TRACE("head pan " + std::to_string(options.head_pan_rad) + " rad, tilt " +
                 std::to_string(options.head_tilt_rad) + " rad");
    const MjModelPtr model = LoadMjcfString(StandalonePr2Mjcf(options), "pr2");
    const MjDataPtr data = MakeData(*model);
    mj_forward(model.get(), data.get());  // cameras are placed by mj_camlight
    const int torso = mj_name2id(model.get(), mjOBJ_BODY, kTorsoBody);
    const int camera = mj_name2id(model.get(), mjOBJ_CAMERA, kHeadCamera);
    const Eigen::Isometry3d got = Frame(data->xpos + 3 * torso, data->xmat + 9 * torso).inverse() *
                                  Frame(data->cam_xpos + 3 * camera, data->cam_xmat + 9 * camera);
    const Eigen::Isometry3d& optical = row.pose;
    EXPECT_LT((got.translation() - optical.translation()).norm(), 1e-9);
    // The camera looks along -z: that must be the optical frame's +z (its viewing direction).
    EXPECT_LT((-got.linear().col(2) - optical.linear().col(2)).norm(), 1e-9);
    // Camera y is up in the image, optical y is down.
    EXPECT_LT((got.linear().col(1) + optical.linear().col(1)).norm(), 1e-9);
    EXPECT_LT((got.linear().col(0) - optical.linear().col(0)).norm(), 1e-9);
    ++compared;
  }
  EXPECT_EQ(compared, kFixtureHeadConfigs);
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
  std::string text = ReadFile(DefaultPr2UrdfPath());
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
              ::testing::ThrowsMessage<base::InputError>(
                  HasSubstr("RobotMjcfOptions.torso_lift_m: expected a value in [0, 0.33] m, "
                            "got 0.5")));
  options = RobotMjcfOptions();
  options.head_tilt_rad = 2.0;
  EXPECT_THAT([&] { GeneratePr2Mjcf(options); },
              ::testing::ThrowsMessage<base::InputError>(
                  HasSubstr("RobotMjcfOptions.head_tilt_rad: expected a value within the "
                            "limits of head_tilt_joint")));
  options = RobotMjcfOptions();
  options.attachments["no_such_link"] = "<body/>";
  EXPECT_THAT([&] { GeneratePr2Mjcf(options); },
              ::testing::ThrowsMessage<base::InputError>(
                  HasSubstr("RobotMjcfOptions.attachments: link 'no_such_link'")));
}

}  // namespace
}  // namespace ltldmp::sim
