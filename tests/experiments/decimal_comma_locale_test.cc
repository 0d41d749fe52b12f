// Every text ltldmp writes for another program (JSON, CSV, MJCF, network and demonstration
// files) is the same under a decimal-comma locale as under "C": a host program may set one (a
// Python session after locale.setlocale(locale.LC_ALL, "de_DE.UTF-8")), and printf and streams
// follow it. Each test makes its text in the C locale, switches the C and the global C++ locale
// to de_DE.UTF-8, checks that printf now writes a comma, and makes the text again.

#include "tests/support/decimal_comma_locale.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "experiments/check_command.h"
#include "experiments/cli.h"
#include "experiments/robot/scene_config.h"
#include "experiments/runner/run_command.h"
#include "experiments/episode_metrics.h"
#include "learn/demos/demo_folder.h"
#include "learn/nn/mlp_io.h"
#include "sim/mjcf_writer.h"
#include "sim/robot/pr2_mjcf.h"
#include "sim/tasks/scene_mjcf.h"
#include "sim/tasks/trajectory_io.h"
#include "tests/support/csv_fields.h"
#include "tests/support/scratch_dir.h"

namespace ltldmp::experiments {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const std::string kPourScene = LTLDMP_SCENES_DIR "/pour.yaml";
const std::string kReachScene = LTLDMP_SCENES_DIR "/reach.yaml";

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string PrintfHalf() {
  char buffer[16];
  std::snprintf(buffer, sizeof(buffer), "%.1f", 0.5);
  return buffer;
}

// Skips the test where the locale is missing; fails it if the switch did not take.
#define ENTER_DECIMAL_COMMA_LOCALE(comma)               \
  const test::DecimalCommaLocale comma;                 \
  if (!comma.active()) GTEST_SKIP() << comma.why_not(); \
  ASSERT_EQ(PrintfHalf(), "0,5") << "printf should write a decimal comma now"

sim::PoseTrajectory RandomTrajectory(std::uint64_t seed, int samples) {
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> uniform(-1.5, 1.5);
  sim::PoseTrajectory trajectory;
  trajectory.duration_s = 2.5;
  trajectory.poses.resize(samples, 6);
  for (int i = 0; i < samples; ++i) {
    for (int j = 0; j < 6; ++j) trajectory.poses(i, j) = uniform(random);
  }
  return trajectory;
}

// Numbers of every kind, and counts past 1000 (a grouping locale writes "12.345" for them).
std::string EpisodeJson(const sim::SceneSpec& spec, const sim::SceneLayout& layout) {
  const sim::PoseTrajectory trajectory = RandomTrajectory(3, 1234);
  sim::EpisodeResult result;
  result.completed = false;
  result.stop_reason = "MuJoCo warning at t = 1.250000 s: bad number in qacc";
  result.reach.final_target_distance_m = 0.012345678901234567;
  result.reach.min_bowl_distance_m = 1.0 / 3;
  result.reach.bowl_clearance_m = -2.5e-7;
  result.reach.min_green_distance_m = 1234.5;
  result.pour.balls_total = 12345;
  result.pour.balls_spilled = 1001;
  result.max_tracking_error_m = 0.05;
  result.saturated_steps = 123456;
  result.issues = {{1234, "torque limit"}};
  result.sim_seconds = 6.199999999999539;
  result.wall_seconds = 1.5;
  return FormatEpisodeJson(spec, layout, sim::Carrier::kPr2, trajectory, result);
}

TEST(DecimalCommaLocale, EpisodeJsonIsTheSame) {
  const sim::SceneSpec pour = robot::LoadSceneConfig(kPourScene);
  const sim::SceneSpec reach = robot::LoadSceneConfig(kReachScene);
  const sim::SceneLayout pour_layout = sim::SampleLayout(pour, 12345);
  const sim::SceneLayout reach_layout = sim::SampleLayout(reach, 12345);
  const std::string pour_json = EpisodeJson(pour, pour_layout);
  const std::string reach_json = EpisodeJson(reach, reach_layout);
  EXPECT_THAT(reach_json, HasSubstr("\"seed\":12345,"));
  EXPECT_THAT(reach_json, HasSubstr("\"samples\":1234,"));
  EXPECT_THAT(reach_json, HasSubstr("\"min_green_distance_m\":1234.5,"));
  EXPECT_THAT(pour_json, HasSubstr("\"balls_total\":12345,"));
  EXPECT_THAT(pour_json, HasSubstr("\"saturated_steps\":123456,"));
  EXPECT_THAT(pour_json, HasSubstr("\"issues\":[{\"sample\":1234,\"what\":\"torque limit\"}]"));
  ENTER_DECIMAL_COMMA_LOCALE(comma);
  EXPECT_EQ(EpisodeJson(pour, pour_layout), pour_json);
  EXPECT_EQ(EpisodeJson(reach, reach_layout), reach_json);
}

TEST(DecimalCommaLocale, CheckJsonIsTheSame) {
  const learn::ltl::Evaluation evaluation{0.077031742034940787, 1234.5, false};
  const std::string json = FormatEvaluationJson(evaluation);
  EXPECT_EQ(json, R"({"loss":0.07703174203494079,"exact_loss":1234.5,"satisfied":false})");
  ENTER_DECIMAL_COMMA_LOCALE(comma);
  EXPECT_EQ(FormatEvaluationJson(evaluation), json);
}

TEST(DecimalCommaLocale, TrajectoryFilesAreTheSame) {
  const test::ScratchDir dir;
  const sim::PoseTrajectory trajectory = RandomTrajectory(5, 50);
  const std::string csv = sim::FormatTrajectoryCsv(trajectory);
  sim::WriteAuthorsDemo(trajectory, dir.path() / "c", 0);
  {
    ENTER_DECIMAL_COMMA_LOCALE(comma);
    EXPECT_EQ(sim::FormatTrajectoryCsv(trajectory), csv);
    sim::WriteAuthorsDemo(trajectory, dir.path() / "comma", 0);
    const sim::PoseTrajectory read = sim::ParseTrajectoryCsv(csv, "t.csv");
    EXPECT_EQ(read.poses, trajectory.poses);
    EXPECT_EQ(read.duration_s, trajectory.duration_s);
  }
  for (const char* name : {"start-state-0.txt", "rollout-0.txt"}) {
    EXPECT_EQ(ReadFile(dir.path() / "comma" / name), ReadFile(dir.path() / "c" / name)) << name;
  }
}

TEST(DecimalCommaLocale, MjcfIsTheSame) {
  const sim::SceneSpec pour = robot::LoadSceneConfig(kPourScene);
  const sim::SceneSpec reach = robot::LoadSceneConfig(kReachScene);
  const sim::SceneLayout pour_layout = sim::SampleLayout(pour, 7);
  const sim::SceneLayout reach_layout = sim::SampleLayout(reach, 7);
  sim::MjcfElement element("geom", sim::kSceneDigits);
  element.Set("size", {0.025, 1234.5, 1.0 / 3}).Set("count", 12345);
  const std::string element_text = element.Text();
  EXPECT_EQ(element_text, "<geom size=\"0.025 1234.5 0.333333333333\" count=\"12345\"/>\n");
  const std::string pour_mjcf = sim::SceneMjcf(pour, pour_layout, sim::Carrier::kPr2);
  const std::string reach_mjcf = sim::SceneMjcf(reach, reach_layout, sim::Carrier::kFloatingHands);
  const std::string robot = sim::StandalonePr2Mjcf(sim::RobotMjcfOptions{});
  ENTER_DECIMAL_COMMA_LOCALE(comma);
  EXPECT_EQ(element.Text(), element_text);
  EXPECT_EQ(sim::SceneMjcf(pour, pour_layout, sim::Carrier::kPr2), pour_mjcf);
  EXPECT_EQ(sim::SceneMjcf(reach, reach_layout, sim::Carrier::kFloatingHands), reach_mjcf);
  // The URDF is read under the locale too (urdfdom), so this also checks its numbers.
  EXPECT_EQ(sim::StandalonePr2Mjcf(sim::RobotMjcfOptions{}), robot);
}

TEST(DecimalCommaLocale, NetworkAndDemonstrationFilesAreTheSame) {
  std::mt19937_64 random(11);
  const learn::nn::Mlp mlp({3, {4}, 2}, random);
  const std::string network = learn::nn::MlpToText(mlp);
  const test::ScratchDir dir;
  std::vector<learn::demos::DemoRecord> records(2);
  std::uniform_real_distribution<double> uniform(-1000, 1000);
  for (learn::demos::DemoRecord& record : records) {
    record.inputs = Eigen::VectorXd::NullaryExpr(4, [&] { return uniform(random); });
    record.trajectory = Eigen::MatrixXd::NullaryExpr(10, 2, [&] { return uniform(random); });
  }
  learn::demos::WriteDemoFolder(dir.path() / "c", records);
  {
    ENTER_DECIMAL_COMMA_LOCALE(comma);
    EXPECT_EQ(learn::nn::MlpToText(mlp), network);
    learn::demos::WriteDemoFolder(dir.path() / "comma", records);
  }
  for (const char* name :
       {"start-state-0.txt", "rollout-0.txt", "start-state-1.txt", "rollout-1.txt"}) {
    EXPECT_EQ(ReadFile(dir.path() / "comma" / name), ReadFile(dir.path() / "c" / name)) << name;
  }
}

// The cells of a run's CSV file, without the columns that depend on the clock or the build.
std::string WithoutClockColumns(const std::string& csv) {
  const std::vector<std::vector<std::string>> rows = test::CsvFields(csv);
  std::string out;
  for (const std::vector<std::string>& row : rows) {
    for (size_t i = 0; i < row.size(); ++i) {
      const std::string& name = i < rows[0].size() ? rows[0][i] : "";
      if (name.find("seconds") != std::string::npos || name == "commit" || name == "build" ||
          name == "cpu") {
        continue;
      }
      out += row[i] + "|";
    }
    out += "\n";
  }
  return out;
}

// Every file of a results folder (table.md without its provenance line), by relative path.
std::map<std::string, std::string> ResultFiles(const fs::path& folder) {
  std::map<std::string, std::string> files;
  for (const fs::directory_entry& entry : fs::recursive_directory_iterator(folder)) {
    if (!entry.is_regular_file()) continue;
    const std::string name = fs::relative(entry.path(), folder).string();
    const std::string text = ReadFile(entry.path());
    if (entry.path().extension() == ".csv") {
      files[name] = WithoutClockColumns(text);
    } else if (entry.path().extension() == ".md") {
      files[name] = text.substr(0, text.find("commit "));
    } else {
      files[name] = text;
    }
  }
  return files;
}

TEST(DecimalCommaLocale, ResultsFoldersAreTheSame) {
  // One 2-D run that saves its scenes (files/<run>/*.csv) and a sweep of the demo kind; their
  // metrics, logs and table are all numbers with decimals.
  const test::ScratchDir dir;
  dir.Write("two_d.yaml",
            "name: two_d\nkind: two_d\nsettings:\n  train_count: 1\n  test_count: 1\n"
            "  epochs: 20\n  log_every: 5\n  save_scenes: 1\n  learning_rate: 0.0025\n"
            "grid:\n  task: [avoid]\n  mode: [train]\n  seed: [3]\n"
            "table:\n  group_by: [task]\n  columns: [train_imitation, train_constraint_soft]\n");
  dir.Write("demo.yaml",
            "name: demo\nkind: demo\nsettings:\n  epochs: 30\n  noise: 0.25\n"
            "grid:\n  learning_rate: [0.05, 1.5]\n  seed: [1, 2]\n"
            "table:\n  group_by: [learning_rate]\n  columns: [final_loss, slope_error]\n");
  const auto run = [&](const std::string& experiment, const std::string& out) {
    runner::RunArgs args;
    args.experiment_file = dir.File(experiment);
    args.out_dir = dir.File(out);
    std::ostringstream table, err;
    runner::RunExperiment(args, ExperimentKinds(), table, err, {});
    return ResultFiles(args.out_dir);
  };
  const auto two_d = run("two_d.yaml", "two_d_c");
  const auto demo = run("demo.yaml", "demo_c");
  ASSERT_EQ(two_d.count("results.csv"), 1u);
  ASSERT_GE(two_d.size(), 5u);  // results, table, run record, log, saved scenes
  EXPECT_THAT(demo.at("results.csv"), HasSubstr("|0.25|"));
  ENTER_DECIMAL_COMMA_LOCALE(comma);
  EXPECT_EQ(run("two_d.yaml", "two_d_comma"), two_d);
  EXPECT_EQ(run("demo.yaml", "demo_comma"), demo);
}

}  // namespace
}  // namespace ltldmp::experiments
