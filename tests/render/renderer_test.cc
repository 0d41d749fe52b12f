#include "render/renderer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cmath>
#include <iostream>
#include <stdexcept>
#include <string>

#include "base/input_error.h"
#include "render/perception.h"
#include "sim/mujoco_model.h"
#include "tests/render/test_scenes.h"

namespace ltldmp::render {
namespace {

using testing::CubesScene;
using ::testing::HasSubstr;
using testing::kCubeHalf;
using testing::kRedCenter;

struct Loaded {
  sim::MjModelPtr model;
  sim::MjDataPtr data;
};

Loaded Load(const std::string& mjcf) {
  Loaded loaded;
  loaded.model = sim::LoadMjcfString(mjcf, "render test scene");
  loaded.data = sim::MakeData(*loaded.model);
  mj_forward(loaded.model.get(), loaded.data.get());
  EXPECT_EQ(sim::DescribeWarnings(*loaded.data), "");
  return loaded;
}

RenderOptions Sized(int width, int height) {
  RenderOptions options;
  options.width = width;
  options.height = height;
  return options;
}

RenderOptions ColourOnly(int width, int height) {
  RenderOptions options = Sized(width, height);
  options.depth = false;
  return options;
}

RenderOptions FewGeoms(int max_decoration_geoms) {
  RenderOptions options = Sized(64, 48);
  options.max_decoration_geoms = max_decoration_geoms;
  return options;
}

const uint8_t* Pixel(const Frame& frame, int col, int row) {
  return &frame.rgb[3 * (static_cast<size_t>(row) * frame.width + col)];
}

TEST(Renderer, RedCubeAppearsWhereTheCameraProjectsItsCentre) {
  Loaded s = Load(CubesScene());
  Renderer renderer(*s.model);
  const Frame frame = renderer.Render(*s.data, "front");
  ASSERT_EQ(frame.width, 640);
  ASSERT_EQ(frame.height, 480);
  ASSERT_EQ(frame.rgb.size(), 640u * 480u * 3u);
  // The front face's centre, computed from the camera pose and fovy, not from the renderer.
  const Eigen::Vector3d face_center = kRedCenter - Eigen::Vector3d(0, kCubeHalf, 0);
  const Projection p =
      ProjectPoint(GetCameraPose(*s.model, *s.data, "front"), 640, 480, face_center);
  const uint8_t* px = Pixel(frame, static_cast<int>(p.column), static_cast<int>(p.row));
  EXPECT_GT(px[0], 100) << "r";
  EXPECT_LT(px[1], px[0] / 3) << "g";
  EXPECT_LT(px[2], px[0] / 3) << "b";
  // The image is not upside down: far above the cube is empty (black), the floor below is grey.
  const uint8_t* above = Pixel(frame, static_cast<int>(p.column), 5);
  EXPECT_LT(above[0] + above[1] + above[2], 30);
  const uint8_t* below = Pixel(frame, static_cast<int>(p.column), 470);
  EXPECT_GT(below[1], 40);
  EXPECT_NEAR(below[0], below[1], 3);
}

TEST(Renderer, DepthIsTheDistanceAlongTheOpticalAxis) {
  Loaded s = Load(CubesScene());
  Renderer renderer(*s.model);
  const Frame frame = renderer.Render(*s.data, "front");
  ASSERT_EQ(frame.depth_m.size(), 640u * 480u);
  const CameraPose camera = GetCameraPose(*s.model, *s.data, "front");
  // Points on the front face (y = 0.15) are 1.15 m from the camera (y = -1) along the axis,
  // also away from the image centre.
  for (const Eigen::Vector3d& offset : {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.03, 0, 0.03),
                                        Eigen::Vector3d(-0.03, 0, -0.02)}) {
    const Eigen::Vector3d point = kRedCenter - Eigen::Vector3d(0, kCubeHalf, 0) + offset;
    const Projection p = ProjectPoint(camera, 640, 480, point);
    const float depth =
        frame.depth_m[static_cast<size_t>(p.row) * 640 + static_cast<size_t>(p.column)];
    EXPECT_NEAR(depth, 1.15, 1e-3) << "at " << offset.transpose();
  }
  // Where nothing is drawn, the depth is the far clipping distance.
  EXPECT_NEAR(frame.depth_m[5 * 640 + 320], renderer.zfar_m(), 1e-3 * renderer.zfar_m());
}

TEST(Renderer, SameStateRendersByteIdentical) {
  Loaded s = Load(CubesScene());
  Renderer renderer(*s.model);
  const Frame a = renderer.Render(*s.data, "oblique");
  const Frame b = renderer.Render(*s.data, "oblique");
  EXPECT_EQ(a.rgb, b.rgb);
  EXPECT_EQ(a.depth_m, b.depth_m);
}

TEST(Renderer, FreeCameraSeesTheScene) {
  Loaded s = Load(CubesScene());
  Renderer renderer(*s.model, Sized(160, 120));
  const Frame frame = renderer.Render(*s.data, "free");
  int lit = 0;
  for (size_t k = 0; k < frame.rgb.size(); k += 3) lit += frame.rgb[k] + frame.rgb[k + 1] > 60;
  EXPECT_GT(lit, 160 * 120 / 10);
}

TEST(Renderer, UnknownCameraListsTheModelsCameras) {
  Loaded s = Load(CubesScene());
  Renderer renderer(*s.model, Sized(64, 48));
  try {
    renderer.Render(*s.data, "head");
    FAIL() << "no exception";
  } catch (const base::InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("unknown camera 'head'"));
    EXPECT_THAT(e.what(), HasSubstr("front, overhead, oblique"));
    EXPECT_THAT(e.what(), HasSubstr("\"free\""));
  }
}

TEST(Renderer, SizeAboveTheOffscreenBufferNamesOffwidth) {
  Loaded s = Load(CubesScene(320, 240));
  try {
    Renderer renderer(*s.model, Sized(640, 480));
    FAIL() << "no exception";
  } catch (const base::InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("640x480 exceeds the model's offscreen buffer 320x240"));
    EXPECT_THAT(e.what(), HasSubstr("offwidth=\"640\""));
  }
  EXPECT_NO_THROW(Renderer(*s.model, Sized(320, 240)));
}

TEST(RenderOptions, ValidateNamesTheBadField) {
  RenderOptions options;
  options.height = 0;
  try {
    options.Validate();
    FAIL() << "no exception";
  } catch (const base::InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("RenderOptions.height"));
    EXPECT_THAT(e.what(), HasSubstr("got 0"));
  }
}

TEST(Renderer, MultisamplingGivesTheSameContentWithSmootherEdges) {
  Loaded s = Load(CubesScene());
  RenderOptions options;
  options.multisamples = 4;
  Renderer smooth(*s.model, options);
  Renderer sharp(*s.model);
  const Frame a = smooth.Render(*s.data, "front");
  const Frame b = sharp.Render(*s.data, "front");
  const Projection p = ProjectPoint(GetCameraPose(*s.model, *s.data, "front"), 640, 480,
                                    kRedCenter - Eigen::Vector3d(0, kCubeHalf, 0));
  const uint8_t* pa = Pixel(a, static_cast<int>(p.column), static_cast<int>(p.row));
  const uint8_t* pb = Pixel(b, static_cast<int>(p.column), static_cast<int>(p.row));
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(pa[c], pb[c], 2) << "channel " << c;
  EXPECT_NE(a.rgb, b.rgb) << "anti-aliased edges differ";
}

TEST(RenderOptions, MultisamplesMustBeAPowerOfTwo) {
  RenderOptions options;
  options.multisamples = 3;
  try {
    options.Validate();
    FAIL() << "no exception";
  } catch (const base::InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("RenderOptions.multisamples"));
    EXPECT_THAT(e.what(), HasSubstr("got 3"));
  }
}

TEST(Renderer, WithoutDepthReturnsColourOnly) {
  Loaded s = Load(CubesScene());
  Renderer renderer(*s.model, ColourOnly(64, 48));
  const Frame frame = renderer.Render(*s.data, "front");
  EXPECT_EQ(frame.rgb.size(), 64u * 48u * 3u);
  EXPECT_TRUE(frame.depth_m.empty());
}

TEST(Renderer, PathRegionAndCaptionAreDrawn) {
  for (Path::Style style : {Path::Style::kLine, Path::Style::kCapsule}) {
    SCOPED_TRACE(style == Path::Style::kLine ? "lines" : "capsules");
    Loaded s = Load(CubesScene());
    Renderer renderer(*s.model);
    const CameraPose camera = GetCameraPose(*s.model, *s.data, "front");
    const Frame plain = renderer.Render(*s.data, "front");

    Decorations decorations;
    Path path;
    path.points = {Eigen::Vector3d(-0.4, 0.0, 0.30), Eigen::Vector3d(0.0, 0.0, 0.30),
                   Eigen::Vector3d(0.4, 0.0, 0.30)};
    path.rgba = {0.0f, 0.0f, 1.0f, 1.0f};
    path.radius_m = 0.01;
    path.style = style;
    decorations.paths.push_back(path);
    Region region;
    region.shape = Region::Shape::kSphere;
    region.center = Eigen::Vector3d(-0.3, 0.0, 0.15);
    region.half_size = Eigen::Vector3d::Constant(0.06);
    region.rgba = {1.0f, 1.0f, 0.0f, 0.4f};
    decorations.regions.push_back(region);
    decorations.caption = "planned\nexecuted";
    const Frame decorated = renderer.Render(*s.data, "front", decorations);

    const Projection on_path = ProjectPoint(camera, 640, 480, Eigen::Vector3d(0.2, 0.0, 0.30));
    const uint8_t* px =
        Pixel(decorated, static_cast<int>(on_path.column), static_cast<int>(on_path.row));
    EXPECT_GT(px[2], 100);
    EXPECT_LT(px[0], 40);
    const Projection in_region = ProjectPoint(camera, 640, 480, region.center);
    const uint8_t* before =
        Pixel(plain, static_cast<int>(in_region.column), static_cast<int>(in_region.row));
    const uint8_t* after =
        Pixel(decorated, static_cast<int>(in_region.column), static_cast<int>(in_region.row));
    // Translucent yellow over the black background: red and green rise, the floor stays visible
    // elsewhere.
    EXPECT_GT(after[0], before[0] + 30);
    EXPECT_GT(after[1], before[1] + 30);
    int changed_top_left = 0;
    for (int row = 0; row < 60; ++row) {
      for (int col = 0; col < 200; ++col) {
        changed_top_left += Pixel(decorated, col, row)[0] != Pixel(plain, col, row)[0];
      }
    }
    EXPECT_GT(changed_top_left, 100) << "caption text";
  }
}

TEST(Renderer, BadDecorationsSayWhichOne) {
  Loaded s = Load(CubesScene());
  Renderer renderer(*s.model, FewGeoms(3));
  Decorations decorations;
  Path path;
  path.points.assign(5, Eigen::Vector3d(0, 0, 0.5));
  decorations.paths.push_back(path);
  try {
    renderer.Render(*s.data, "front", decorations);
    FAIL() << "no exception";
  } catch (const base::InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("need 4 geoms"));
    EXPECT_THAT(e.what(), HasSubstr("max_decoration_geoms = 3"));
  }
  decorations.paths[0].points.resize(2);
  decorations.paths[0].rgba[3] = 2.0f;
  try {
    renderer.Render(*s.data, "front", decorations);
    FAIL() << "no exception";
  } catch (const base::InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("Decorations.paths[0].rgba"));
  }
}

TEST(DepthBufferToMetres, MapsTheClipPlanesToThemselves) {
  EXPECT_NEAR(DepthBufferToMetres(0.0, 0.05, 50.0), 0.05, 1e-12);
  EXPECT_NEAR(DepthBufferToMetres(1.0, 0.05, 50.0), 50.0, 1e-9);
  EXPECT_GT(DepthBufferToMetres(0.5, 0.05, 50.0), 0.05);
}

// Speed is reported, never asserted. Run with
//   ltldmp_render_test --gtest_also_run_disabled_tests --gtest_filter='RendererSpeed.*'
void ReportSpeed(int spheres, int offsamples, bool depth, bool decorate,
                 Path::Style style = Path::Style::kLine, bool caption = true) {
  Loaded s = Load(testing::SpheresInABox(spheres, offsamples));
  for (int i = 0; i < 200; ++i) mj_step(s.model.get(), s.data.get());
  RenderOptions options;
  options.depth = depth;
  options.multisamples = -1;
  const auto built = std::chrono::steady_clock::now();
  Renderer renderer(*s.model, options);
  std::cout << "[ measured ] Renderer construction "
            << std::chrono::duration<double>(std::chrono::steady_clock::now() - built).count()
            << " s\n";
  Decorations decorations;
  if (decorate) {
    for (int p = 0; p < 2; ++p) {
      Path path;
      for (int k = 0; k < 100; ++k) {
        path.points.emplace_back(0.25 * std::cos(0.06 * k), 0.25 * std::sin(0.06 * k),
                                 0.3 + 0.05 * p + 0.001 * k);
      }
      path.style = style;
      path.rgba = p == 0 ? std::array<float, 4>{0.1f, 0.3f, 0.9f, 1.0f}
                         : std::array<float, 4>{0.9f, 0.5f, 0.1f, 1.0f};
      decorations.paths.push_back(path);
    }
    for (int r = 0; r < 3; ++r) {
      Region region;
      region.shape = r == 0 ? Region::Shape::kBox : Region::Shape::kSphere;
      region.center = Eigen::Vector3d(-0.15 + 0.15 * r, 0.0, 0.25);
      decorations.regions.push_back(region);
    }
    if (caption) decorations.caption = "planned (blue)\nexecuted (orange)\nt = 1.00 s";
  }
  renderer.Render(*s.data, "view", decorations);  // warm-up: shader compilation
  constexpr int kFrames = 30;
  RenderTimings sum;
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < kFrames; ++i) {
    renderer.Render(*s.data, "view", decorations);
    const RenderTimings& t = renderer.last_timings();
    sum.update_scene_s += t.update_scene_s;
    sum.render_s += t.render_s;
    sum.read_pixels_s += t.read_pixels_s;
    sum.convert_s += t.convert_s;
  }
  const double total =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << "[ measured ] 640x480, " << s.model->ngeom << " geoms, offsamples " << offsamples
            << ", depth " << depth << ", decorations " << decorate
            << (decorate ? (style == Path::Style::kLine ? " (lines" : " (capsules") : "")
            << (decorate ? (caption ? ", caption)" : ", no caption)") : "") << ": "
            << kFrames / total << " frames/s; per frame ms: update "
            << 1e3 * sum.update_scene_s / kFrames << ", render " << 1e3 * sum.render_s / kFrames
            << ", readPixels " << 1e3 * sum.read_pixels_s / kFrames << ", convert "
            << 1e3 * sum.convert_s / kFrames << "\n";
}

TEST(RendererSpeed, DISABLED_ReportsFramesPerSecond) {
  for (int offsamples : {4, 0}) {
    for (bool depth : {true, false}) ReportSpeed(100, offsamples, depth, false);
    ReportSpeed(100, offsamples, true, true);
    ReportSpeed(300, offsamples, true, true);
  }
  ReportSpeed(100, 0, true, true, Path::Style::kCapsule);
  ReportSpeed(100, 0, true, true, Path::Style::kLine, false);
}

}  // namespace
}  // namespace ltldmp::render
