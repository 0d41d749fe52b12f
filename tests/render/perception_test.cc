#include "render/perception.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>

#include "base/input_error.h"
#include "render/renderer.h"
#include "sim/mujoco_model.h"
#include "tests/render/test_scenes.h"

namespace ltldmp::render {
namespace {

using testing::CubesScene;
using ::testing::HasSubstr;
using testing::kCubeHalf;
using testing::kGreenCenter;
using testing::kRedCenter;

LocateOptions Hue(double hue_deg, double cube_half) {
  LocateOptions options;
  options.color.space = ColorSegmentation::Space::kHsv;
  options.color.hue_deg = hue_deg;
  options.box_half_extents_m = Eigen::Vector3d::Constant(cube_half);
  return options;
}

class PerceptionScene : public ::testing::Test {
 protected:
  void SetUp() override {
    model_ = sim::LoadMjcfString(CubesScene(), "perception scene");
    data_ = sim::MakeData(*model_);
    mj_forward(model_.get(), data_.get());
    ASSERT_EQ(sim::DescribeWarnings(*data_), "");
    renderer_ = std::make_unique<Renderer>(*model_);
  }
  Detection Locate(const std::string& camera, const LocateOptions& options) {
    const Frame frame = renderer_->Render(*data_, camera);
    return LocateByColor(frame, GetCameraPose(*model_, *data_, camera), options);
  }
  sim::MjModelPtr model_;
  sim::MjDataPtr data_;
  std::unique_ptr<Renderer> renderer_;
};

TEST(CameraPose, ProjectAndBackProjectAreInverse) {
  CameraPose camera;
  camera.position = Eigen::Vector3d(0.3, -0.2, 1.0);
  // Rotation about z by 30 degrees then looking down by 120 degrees about x.
  camera.rotation = (Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()) *
                     Eigen::AngleAxisd(2.1, Eigen::Vector3d::UnitX()))
                        .toRotationMatrix();
  camera.fovy_deg = 58.0;
  const Eigen::Vector3d point(0.1, 0.4, 0.2);
  const Projection p = ProjectPoint(camera, 640, 480, point);
  ASSERT_GT(p.depth_m, 0.0);
  const Eigen::Vector3d back = BackProject(camera, 640, 480, p.column, p.row, p.depth_m);
  EXPECT_LT((back - point).norm(), 1e-12);
}

TEST(CameraPose, ImageCentreIsOnTheOpticalAxis) {
  CameraPose camera;  // at the origin looking along -z
  const Projection p = ProjectPoint(camera, 640, 480, Eigen::Vector3d(0, 0, -2));
  EXPECT_DOUBLE_EQ(p.column, 320.0);
  EXPECT_DOUBLE_EQ(p.row, 240.0);
  EXPECT_DOUBLE_EQ(p.depth_m, 2.0);
  // fovy spans the image height: a point at the top edge of the view lands on row 0.
  const double top = 2.0 * std::tan(0.5 * 45.0 * 3.14159265358979323846 / 180.0);
  EXPECT_NEAR(ProjectPoint(camera, 640, 480, Eigen::Vector3d(0, top, -2)).row, 0.0, 1e-9);
}

TEST_F(PerceptionScene, FindsRedAndGreenCubesFromAboveWithinOneCentimetre) {
  for (const auto& [hue, center] : {std::pair(0.0, kRedCenter), std::pair(120.0, kGreenCenter)}) {
    const Detection d = Locate("overhead", Hue(hue, kCubeHalf));
    ASSERT_TRUE(d.found) << d.reason;
    const double error = (d.position - center).norm();
    std::cout << "[ measured ] overhead hue " << hue << ": " << d.pixel_count
              << " px, centre error " << error * 1000 << " mm, surface-centroid error "
              << (d.surface_centroid - center).norm() * 1000 << " mm\n";
    EXPECT_LT(error, 0.01);
    EXPECT_GT(d.pixel_count, 500);
  }
}

TEST_F(PerceptionScene, FindsCubesFromTheFrontWithinOneCentimetre) {
  for (const auto& [hue, center] : {std::pair(0.0, kRedCenter), std::pair(120.0, kGreenCenter)}) {
    const Detection d = Locate("front", Hue(hue, kCubeHalf));
    ASSERT_TRUE(d.found) << d.reason;
    const double error = (d.position - center).norm();
    std::cout << "[ measured ] front hue " << hue << ": " << d.pixel_count << " px, centre error "
              << error * 1000 << " mm\n";
    EXPECT_LT(error, 0.01);
  }
}

TEST_F(PerceptionScene, FindsCubesFromAnObliqueHeadCameraWithinOneCentimetre) {
  for (const auto& [hue, center] : {std::pair(0.0, kRedCenter), std::pair(120.0, kGreenCenter)}) {
    const Detection d = Locate("oblique", Hue(hue, kCubeHalf));
    ASSERT_TRUE(d.found) << d.reason;
    const double error = (d.position - center).norm();
    std::cout << "[ measured ] oblique hue " << hue << ": " << d.pixel_count << " px, centre error "
              << error * 1000 << " mm, surface-centroid error "
              << (d.surface_centroid - center).norm() * 1000 << " mm\n";
    EXPECT_LT(error, 0.01);
  }
}

TEST_F(PerceptionScene, FindsTheBallWithTheSphereCorrection) {
  for (const std::string camera : {"overhead", "front", "oblique"}) {
    LocateOptions options;
    options.color.hue_deg = 60.0;
    options.sphere_radius_m = testing::kBallRadius;
    const Detection d = Locate(camera, options);
    ASSERT_TRUE(d.found) << d.reason;
    const double error = (d.position - testing::kBallCenter).norm();
    std::cout << "[ measured ] ball from " << camera << ": " << d.pixel_count
              << " px, centre error " << error * 1000 << " mm, surface-centroid error "
              << (d.surface_centroid - testing::kBallCenter).norm() * 1000 << " mm\n";
    EXPECT_LT(error, 0.01) << camera;
  }
}

TEST_F(PerceptionScene, RgbToleranceSegmentationFindsTheRedCube) {
  LocateOptions options;
  options.color.space = ColorSegmentation::Space::kRgb;
  options.color.rgb = {200, 30, 30};
  options.color.rgb_tolerance = 90;
  options.box_half_extents_m = Eigen::Vector3d::Constant(kCubeHalf);
  const Detection d = Locate("overhead", options);
  ASSERT_TRUE(d.found) << d.reason;
  EXPECT_LT((d.position - kRedCenter).norm(), 0.01);
}

TEST_F(PerceptionScene, AbsentColourIsNotFoundWithAReason) {
  const Detection d = Locate("overhead", Hue(240.0, 0.0));  // nothing blue in the scene
  EXPECT_FALSE(d.found);
  EXPECT_EQ(d.pixel_count, 0);
  EXPECT_THAT(d.reason, HasSubstr("only 0 pixels of the target colour"));
}

TEST(LocateByColor, FrameWithoutDepthIsRejectedWithAHint) {
  Frame frame;
  frame.width = 2;
  frame.height = 2;
  frame.rgb.assign(12, 0);
  try {
    LocateByColor(frame, CameraPose(), LocateOptions());
    FAIL() << "no exception";
  } catch (const base::InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("RenderOptions.depth = true"));
    EXPECT_THAT(e.what(), HasSubstr("got 0"));
  }
}

TEST(LocateOptions, ValidateNamesTheBadField) {
  LocateOptions options;
  options.color.hue_deg = 400.0;
  try {
    options.Validate();
    FAIL() << "no exception";
  } catch (const base::InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("ColorSegmentation.hue_deg"));
    EXPECT_THAT(e.what(), HasSubstr("400"));
  }
  options = LocateOptions();
  options.min_pixels = 0;
  EXPECT_THROW(options.Validate(), base::InputError);
}

TEST(GetCameraPose, UnknownCameraListsTheCameras) {
  sim::MjModelPtr model = sim::LoadMjcfString(CubesScene(), "scene");
  sim::MjDataPtr data = sim::MakeData(*model);
  try {
    GetCameraPose(*model, *data, "kinect");
    FAIL() << "no exception";
  } catch (const base::InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("'kinect'"));
    EXPECT_THAT(e.what(), HasSubstr("front, overhead, oblique"));
  }
}

}  // namespace
}  // namespace ltldmp::render
