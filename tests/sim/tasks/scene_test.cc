#include "sim/tasks/scene.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "base/input_error.h"
#include "sim/tasks/metrics.h"

namespace ltldmp::sim {
namespace {

using ::testing::HasSubstr;

TEST(SceneFiles, EveryMjcfFileInScenesLoads) {
  int loaded = 0;
  for (const auto& entry : std::filesystem::directory_iterator(LTLDMP_SCENES_DIR)) {
    if (entry.path().extension() != ".xml") continue;
    SCOPED_TRACE(entry.path().string());
    MjModelPtr model = LoadMjcfFile(entry.path().string());
    MjDataPtr data = MakeData(*model);
    for (int i = 0; i < 10; ++i) mj_step(model.get(), data.get());
    EXPECT_EQ(DescribeWarnings(*data), "");
    EXPECT_GE(mj_name2id(model.get(), mjOBJ_CAMERA, "overview"), 0);
    ++loaded;
  }
  EXPECT_GE(loaded, 2);  // pour.xml and reach.xml
}

TEST(Scene, PourSceneKnowsCupBallsAndContainer) {
  SceneSpec spec;
  spec.pour.ball_count = 20;
  const Scene scene(spec, SampleLayout(spec, 1));
  EXPECT_EQ(scene.ball_bodies().size(), 20u);
  EXPECT_GE(scene.cup_body(), 0);
  EXPECT_GE(scene.container_body(), 0);
  EXPECT_GE(scene.hand_mocap(), 0);
  EXPECT_EQ(scene.red_cube_body(), -1);
  // Cup: bottom + 16 walls; container: bottom + 4 walls.
  int cup_geoms = 0;
  for (int g = 0; g < scene.model().ngeom; ++g) {
    if (scene.model().geom_bodyid[g] == scene.cup_body()) ++cup_geoms;
  }
  EXPECT_EQ(cup_geoms, 17);
  EXPECT_EQ(scene.model().opt.solver, mjSOL_CG);
  EXPECT_EQ(scene.model().opt.timestep, spec.timestep_s);
}

TEST(Scene, BallsHaveTheirOwnMassAndInertiaWithEitherCarrier) {
  // A solid sphere: m = 4/3 pi r^3 rho, I = 2/5 m r^2 about every axis. The PR-2's compiler
  // bounds apply to the whole document; a boundinertia of 1e-6 raises the balls' inertia
  // 25-fold, and the same pour spills 18 balls with the arm and 50 with floating hands.
  SceneSpec spec;
  spec.pour.ball_count = 5;
  const double r = spec.pour.ball_radius_m;
  const double mass = 4.0 / 3.0 * M_PI * r * r * r * spec.pour.ball_density_kg_m3;
  const double inertia = 0.4 * mass * r * r;
  for (Carrier carrier : {Carrier::kPr2, Carrier::kFloatingHands}) {
    const Scene scene(spec, SampleLayout(spec, 1), carrier);
    for (int body : scene.ball_bodies()) {
      EXPECT_NEAR(scene.model().body_mass[body], mass, 1e-12 * mass);
      for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(scene.model().body_inertia[3 * body + k], inertia, 1e-9 * inertia)
            << (carrier == Carrier::kPr2 ? "pr2" : "floating hands");
      }
    }
  }
}

TEST(Scene, ReachSceneKnowsItsObjects) {
  SceneSpec spec;
  spec.task = Task::kReach;
  const SceneLayout layout = SampleLayout(spec, 5);
  const Scene scene(spec, layout);
  EXPECT_TRUE(scene.ball_bodies().empty());
  ASSERT_GE(scene.red_cube_body(), 0);
  MjDataPtr data = scene.MakeInitialState();
  const Eigen::Vector3d red =
      Eigen::Map<const Eigen::Vector3d>(data->xpos + 3 * scene.red_cube_body());
  EXPECT_NEAR((red - layout.world_from_torso - layout.red_cube).norm(), 0, 1e-9);
  const Eigen::Vector3d tool =
      Eigen::Map<const Eigen::Vector3d>(data->site_xpos + 3 * scene.tool_site());
  EXPECT_NEAR((tool - layout.world_from_torso - layout.left_start.head<3>()).norm(), 0, 1e-9);
}

TEST(Scene, BallsSettleInTheStillCupAndStayThere) {
  const SceneSpec spec;  // 100 balls
  const Scene scene(spec, SampleLayout(spec, 7));
  MjDataPtr data = scene.MakeInitialState();
  EXPECT_EQ(DescribeWarnings(*data), "");
  PourMetrics m = MeasurePour(scene, *data);
  EXPECT_EQ(m.balls_in_cup, 100);
  // Two more seconds held still: nothing leaves, nothing sinks through the bottom, no warning.
  for (int s = 0; s < 1000; ++s) mj_step(&scene.model(), data.get());
  EXPECT_EQ(DescribeWarnings(*data), "");
  m = MeasurePour(scene, *data);
  EXPECT_EQ(m.balls_in_cup, 100);
  EXPECT_EQ(m.balls_spilled, 0);
  Eigen::Vector3d cup;
  Eigen::Matrix3d rotation;
  scene.CupFrame(*data, cup, rotation);
  for (int body : scene.ball_bodies()) {
    const Eigen::Vector3d local =
        rotation.transpose() * (Eigen::Map<const Eigen::Vector3d>(data->xpos + 3 * body) - cup);
    EXPECT_GT(local.z(), spec.pour.ball_radius_m * 0.8) << "ball sank into the bottom";
    EXPECT_LT(std::hypot(local.x(), local.y()),
              spec.pour.cup_inner_radius_m - 0.8 * spec.pour.ball_radius_m)
        << "ball sank into a wall";
  }
}

TEST(Scene, SizesFollowTheBallCount) {
  for (int balls : {20, 100}) {
    SceneSpec spec;
    spec.pour.ball_count = balls;
    for (Carrier carrier : {Carrier::kFloatingHands, Carrier::kPr2}) {
      ClearMujocoWarning();
      const Scene scene(spec, SampleLayout(spec, 1), carrier);
      // 4 N + 100 contacts (scripted pours peak at 2.85 per ball, fast learned ones above 4), 4
      // pyramid rows per contact + 50; the CG solver's stack measured at 25 doubles per dof.
      EXPECT_EQ(scene.model().nconmax, 4 * balls + 100);
      EXPECT_EQ(scene.model().njmax, 4 * scene.model().nconmax + 50);
      EXPECT_EQ(scene.model().nstack, 50 * scene.model().nv + 10000);
      // Compiling with tiny sizes warns about nothing.
      EXPECT_EQ(LastMujocoWarning(), "");
    }
  }
}

TEST(Scene, PourDataStaysSmall) {
  // One mjData of the 100-ball pour: 82 MB with 4 N + 100 contacts and 4 rows per contact
  // (njmax x njmax and njmax x nv arrays); 24 N + 400 rows would make 135 MB. Fails if the
  // sizes grow.
  const SceneSpec spec;
  const Scene scene(spec, SampleLayout(spec, 1), Carrier::kPr2);
  MjDataPtr data = MakeData(scene.model());
  EXPECT_LE(data->nbuffer, 85'000'000);
  EXPECT_LE(scene.model().njmax, 21 * spec.pour.ball_count);
}

TEST(MujocoMemory, BigBlocksAreOnHugePageBoundariesSmallOnesOn64Bytes) {
  InstallMujocoHandlers();  // mjData buffers of the pour scene go through these hooks
  void* big = mju_malloc(size_t{5} << 20);
  void* small = mju_malloc(24);
  ASSERT_NE(big, nullptr);
  ASSERT_NE(small, nullptr);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(big) % (std::uintptr_t{2} << 20), 0u);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(small) % 64, 0u);
  mju_free(big);
  mju_free(small);
}

TEST(Scene, InitialStateIsDeterministic) {
  SceneSpec spec;
  spec.pour.ball_count = 40;
  const Scene scene(spec, SampleLayout(spec, 3));
  MjDataPtr a = scene.MakeInitialState();
  MjDataPtr b = scene.MakeInitialState();
  for (int i = 0; i < scene.model().nq; ++i) ASSERT_EQ(a->qpos[i], b->qpos[i]) << i;
}

TEST(Scene, BadSpecIsRejectedBeforeBuilding) {
  SceneSpec spec;
  spec.pour.cup_wall_count = 3;
  EXPECT_THAT([&] { Scene scene(spec, SceneLayout()); },
              ::testing::ThrowsMessage<base::InputError>(
                  HasSubstr("SceneSpec.pour.cup_wall_count: expected >= 6, got 3")));
}

// The most significant digits of any number in the document's attribute values.
int MostSignificantDigits(const std::string& doc) {
  int most = 0;
  for (size_t i = 0; i < doc.size();) {
    if (!std::isdigit(static_cast<unsigned char>(doc[i]))) {
      ++i;
      continue;
    }
    // A number: digits and at most one point; the exponent's digits do not count.
    std::string digits;
    while (i < doc.size() && (std::isdigit(static_cast<unsigned char>(doc[i])) || doc[i] == '.')) {
      if (doc[i] != '.') digits += doc[i];
      ++i;
    }
    if (i < doc.size() && doc[i] == 'e') {
      ++i;
      while (i < doc.size() && (doc[i] == '-' || doc[i] == '+' || std::isdigit(doc[i]))) ++i;
    }
    const size_t first = digits.find_first_not_of('0');
    if (first != std::string::npos) {
      most = std::max(most, static_cast<int>(digits.size() - first));
    }
  }
  return most;
}

TEST(SceneMjcf, IsTheDocumentTheSceneCompiles) {
  for (const Task task : {Task::kPour, Task::kReach}) {
    SceneSpec spec;
    spec.task = task;
    spec.pour.ball_count = 10;
    const SceneLayout layout = SampleLayout(spec, 4);
    for (const Carrier carrier : {Carrier::kFloatingHands, Carrier::kPr2}) {
      SCOPED_TRACE(TaskName(task) + (carrier == Carrier::kPr2 ? " pr2" : " hands"));
      const std::string doc = SceneMjcf(spec, layout, carrier);
      EXPECT_EQ(Scene(spec, layout, carrier).mjcf(), doc);
      // The scene's own numbers have 12 significant digits; the robot's all 17.
      EXPECT_EQ(MostSignificantDigits(doc), carrier == Carrier::kPr2 ? 17 : 12);
    }
  }
}

}  // namespace
}  // namespace ltldmp::sim
