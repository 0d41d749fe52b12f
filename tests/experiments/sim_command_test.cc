// Tests of `ltldmp sim` and `ltldmp demo`, in-process through RunCli: the demonstration files,
// the metrics as text and JSON, the round trip demo -> sim, both carriers, determinism and the
// messages for bad input. Pour runs use a small scene (few balls, short settling) written to a
// scratch folder, so the whole file stays fast.

#include "experiments/sim_command.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "tests/experiments/run_cli.h"
#include "tests/support/scratch_dir.h"

namespace ltldmp::experiments {
namespace {

using test::CliResult;
using test::RunCli;
using ::testing::HasSubstr;
using ::testing::MatchesRegex;

const std::string kReachScene = LTLDMP_SCENES_DIR "/reach.yaml";

// A pour scene that runs in about half a second (with --hold 0.5), with either carrier.
constexpr char kSmallPour[] =
    "task: pour\n"
    "episode_duration_s: 3.0\n"
    "episode_samples: 60\n"
    "pour:\n"
    "  ball_count: 16\n"
    "  settle_s: 0.3\n";

std::vector<std::string> ReadLines(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// The integer value of `key` in a JSON line of `sim --json`; -1 if absent.
int JsonInt(const std::string& json, const std::string& key) {
  std::smatch match;
  if (!std::regex_search(json, match, std::regex("\"" + key + "\":(-?[0-9]+)[,}]"))) return -1;
  return std::stoi(match[1]);
}

// `sim --json` output without the two wall-clock fields.
std::string WithoutWallClock(const std::string& json) {
  return std::regex_replace(json, std::regex(",\"wall_seconds\":[^,]*,\"realtime_factor\":[^}]*"),
                            "");
}

// Writes the demonstration of `scene` for `seed` to `csv`; fails the test if that fails.
void WriteDemo(const std::string& scene, const std::filesystem::path& csv, int seed,
               const std::string& style = "tip_early") {
  const CliResult demo = RunCli({"demo", "--scene", scene, "--out", csv.string(), "--seed",
                                 std::to_string(seed), "--style", style});
  ASSERT_EQ(demo.exit_code, kExitSuccess) << demo.err;
}

TEST(DemoCommand, WritesTheScenesSampleCountWithTheHeader) {
  const ltldmp::test::ScratchDir dir;
  const std::filesystem::path csv = dir.path() / "demo.csv";
  const CliResult result =
      RunCli({"demo", "--scene", kReachScene, "--out", csv.string(), "--seed", "4"});
  ASSERT_EQ(result.exit_code, kExitSuccess) << result.err;
  EXPECT_EQ(result.err, "");
  EXPECT_THAT(result.out, HasSubstr("wrote " + csv.string() +
                                    ": reach demonstration, seed 4, "
                                    "100 samples over 5 s"));
  const std::vector<std::string> lines = ReadLines(csv);
  ASSERT_EQ(lines.size(), 101u);  // header + scenes/reach.yaml's episode_samples
  EXPECT_EQ(lines[0], "t,x,y,z,roll,pitch,yaw");
  EXPECT_THAT(lines[1], MatchesRegex("0,.*"));
  EXPECT_THAT(lines[100], MatchesRegex("5,.*"));
}

TEST(DemoCommand, WritesTheAuthorsFormatWhenAsked) {
  const ltldmp::test::ScratchDir dir;
  const std::filesystem::path authors = dir.path() / "authors";
  const CliResult result =
      RunCli({"demo", "--scene", kReachScene, "--out", (dir.path() / "demo.csv").string(),
              "--authors-dir", authors.string(), "--index", "3"});
  ASSERT_EQ(result.exit_code, kExitSuccess) << result.err;
  EXPECT_THAT(result.out, HasSubstr("wrote " + (authors / "start-state-3.txt").string() + " and " +
                                    (authors / "rollout-3.txt").string()));
  EXPECT_EQ(ReadLines(authors / "start-state-3.txt").size(), 1u);
  EXPECT_EQ(ReadLines(authors / "rollout-3.txt").size(), 100u);
}

TEST(DemoCommand, AnExistingAuthorsPairNeedsOverwrite) {
  const ltldmp::test::ScratchDir dir;
  const std::filesystem::path authors = dir.path() / "authors";
  const std::string csv = (dir.path() / "demo.csv").string();
  const auto demo = [&](const std::string& seed, bool overwrite) {
    std::vector<std::string> args = {
        "demo", "--scene",       kReachScene,      "--out",   csv, "--seed",
        seed,   "--authors-dir", authors.string(), "--index", "1"};
    if (overwrite) args.push_back("--overwrite");
    return RunCli(args);
  };
  ASSERT_EQ(demo("4", false).exit_code, kExitSuccess);
  const std::vector<std::string> seed4 = ReadLines(authors / "rollout-1.txt");
  const std::vector<std::string> csv4 = ReadLines(csv);

  const CliResult refused = demo("5", false);
  EXPECT_EQ(refused.exit_code, kExitInputError);
  EXPECT_EQ(refused.err, "error: demo folder '" + authors.string() +
                             "': start-state-1.txt already exists; refusing to overwrite the "
                             "pair (pass --overwrite, or overwrite = true, to replace it)\n");
  EXPECT_EQ(ReadLines(authors / "rollout-1.txt"), seed4);
  EXPECT_EQ(ReadLines(csv), csv4);  // a refused pair writes nothing, the CSV neither
  EXPECT_EQ(refused.out, "");

  const CliResult replaced = demo("5", true);
  ASSERT_EQ(replaced.exit_code, kExitSuccess) << replaced.err;
  EXPECT_NE(ReadLines(authors / "rollout-1.txt"), seed4);
}

TEST(DemoCommand, OverwriteWithoutAuthorsDirIsAUsageError) {
  const ltldmp::test::ScratchDir dir;
  const CliResult result = RunCli(
      {"demo", "--scene", kReachScene, "--out", (dir.path() / "d.csv").string(), "--overwrite"});
  EXPECT_EQ(result.exit_code, kExitUsageError);
  EXPECT_THAT(result.err, HasSubstr("--overwrite"));
  EXPECT_THAT(result.err, HasSubstr("--authors-dir"));
}

TEST(DemoCommand, IndexWithoutAuthorsDirIsAUsageError) {
  const ltldmp::test::ScratchDir dir;
  const CliResult result = RunCli(
      {"demo", "--scene", kReachScene, "--out", (dir.path() / "d.csv").string(), "--index", "2"});
  EXPECT_EQ(result.exit_code, kExitUsageError);
  EXPECT_THAT(result.err, HasSubstr("--index"));
  EXPECT_THAT(result.err, HasSubstr("--authors-dir"));
}

TEST(DemoCommand, UnknownStyleIsAUsageError) {
  const ltldmp::test::ScratchDir dir;
  const CliResult result = RunCli({"demo", "--scene", kReachScene, "--out",
                                   (dir.path() / "d.csv").string(), "--style", "sloppy"});
  EXPECT_EQ(result.exit_code, kExitUsageError);
  EXPECT_THAT(result.err, HasSubstr("expected 'tip_early' or 'careful', got 'sloppy'"));
}

TEST(DemoCommand, UnwritableOutputNamesThePath) {
  const ltldmp::test::ScratchDir dir;
  const std::string out = (dir.path() / "no_such_folder" / "d.csv").string();
  const CliResult result = RunCli({"demo", "--scene", kReachScene, "--out", out});
  EXPECT_EQ(result.exit_code, kExitInputError);
  EXPECT_THAT(result.err, HasSubstr("error: " + out));
}

TEST(SimCommand, PrintsTheReachMetricsOfTheDemoWithThePr2) {
  const ltldmp::test::ScratchDir dir;
  const std::filesystem::path csv = dir.path() / "demo.csv";
  WriteDemo(kReachScene, csv, 2);
  const CliResult result = RunCli({"sim", "--scene", kReachScene, "--trajectory", csv.string(),
                                   "--seed", "2", "--hold", "0.2"});
  ASSERT_EQ(result.exit_code, kExitSuccess) << result.err;
  EXPECT_EQ(result.err, "");
  EXPECT_THAT(result.out,
              HasSubstr("task        reach (" + kReachScene + "), seed 2, carrier pr2"));
  EXPECT_THAT(result.out, HasSubstr("100 samples over 5 s, starts 0 m from the scene's start"));
  EXPECT_THAT(result.out, MatchesRegex("(.|\n)*target      final distance [0-9.e-]+ m to the red "
                                       "cube: (not )?reached\n(.|\n)*"));
  EXPECT_THAT(result.out, HasSubstr("bowl        min distance "));
  EXPECT_THAT(result.out, HasSubstr("green       closest approach "));
  EXPECT_THAT(result.out, MatchesRegex("(.|\n)*tracking    max error [0-9.e-]+ m, mean "
                                       "[0-9.e-]+ m\n(.|\n)*"));
  EXPECT_THAT(result.out, HasSubstr("run         completed\n"));
  EXPECT_THAT(result.out, MatchesRegex("(.|\n)*time        [0-9.e+-]+ s simulated in [0-9.e+-]+ s "
                                       "wall \\([0-9.e+-]+x real time\\)\n"));
}

TEST(SimCommand, JsonHasEveryReachFieldOnOneLine) {
  const ltldmp::test::ScratchDir dir;
  const std::filesystem::path csv = dir.path() / "demo.csv";
  WriteDemo(kReachScene, csv, 2);
  const CliResult result = RunCli({"sim", "--scene", kReachScene, "--trajectory", csv.string(),
                                   "--seed", "2", "--carrier", "floating_hands", "--json"});
  ASSERT_EQ(result.exit_code, kExitSuccess) << result.err;
  const std::string number = "-?[0-9]+(\\.[0-9]+)?(e[-+][0-9]+)?";
  const std::string boolean = "(true|false)";
  EXPECT_THAT(result.out,
              MatchesRegex("\\{\"task\":\"reach\",\"seed\":2,\"carrier\":\"floating_hands\","
                           "\"samples\":100,\"duration_s\":5,"
                           "\"final_target_distance_m\":" +
                           number + ",\"reached_target\":" + boolean + ",\"min_bowl_distance_m\":" +
                           number + ",\"bowl_clearance_m\":" + number +
                           ",\"min_green_distance_m\":" + number + ",\"visited_green\":" + boolean +
                           ",\"start_offset_m\":0"
                           ",\"max_tracking_error_m\":" +
                           number + ",\"saturated_steps\":0,\"peak_effort_ratio\":0" +
                           ",\"planned_duration_s\":5,\"executed_duration_s\":" + number +
                           ",\"completed\":true,\"stop_reason\":null,\"issues\":\\[\\],"
                           "\"sim_seconds\":" +
                           number + ",\"wall_seconds\":" + number +
                           ",\"realtime_factor\":" + number + "\\}\n"));
}

TEST(SimCommand, FloatingHandsFollowTheReachDemoExactly) {
  const ltldmp::test::ScratchDir dir;
  const std::filesystem::path csv = dir.path() / "demo.csv";
  WriteDemo(kReachScene, csv, 5);
  const CliResult result = RunCli({"sim", "--scene", kReachScene, "--trajectory", csv.string(),
                                   "--seed", "5", "--carrier", "floating_hands", "--json"});
  ASSERT_EQ(result.exit_code, kExitSuccess) << result.err;
  EXPECT_THAT(result.out, HasSubstr("\"carrier\":\"floating_hands\""));
  // Only rounding: the mocap hand is put where the trajectory says.
  std::smatch error;
  ASSERT_TRUE(
      std::regex_search(result.out, error, std::regex("\"max_tracking_error_m\":([-0-9.e+]+),")))
      << result.out;
  EXPECT_LT(std::stod(error[1]), 1e-9);
  // The demonstrator goes straight to the red cube.
  EXPECT_THAT(result.out, HasSubstr("\"reached_target\":true"));
}

TEST(SimCommand, VideoWritesAnMp4AndTheSameMetrics) {
  const ltldmp::test::ScratchDir dir;
  const std::filesystem::path csv = dir.path() / "demo.csv";
  WriteDemo(kReachScene, csv, 5);
  const std::filesystem::path video = dir.path() / "reach.mp4";
  const CliResult plain = RunCli({"sim", "--scene", kReachScene, "--trajectory", csv.string(),
                                  "--seed", "5", "--carrier", "floating_hands", "--json"});
  const CliResult recorded =
      RunCli({"sim", "--scene", kReachScene, "--trajectory", csv.string(), "--seed", "5",
              "--carrier", "floating_hands", "--json", "--video", video.string()});
  ASSERT_EQ(recorded.exit_code, kExitSuccess) << recorded.err;
  EXPECT_GT(std::filesystem::file_size(video), 1000u);
  EXPECT_EQ(WithoutWallClock(recorded.out), WithoutWallClock(plain.out));
  const CliResult bad = RunCli({"sim", "--scene", kReachScene, "--trajectory", csv.string(),
                                "--carrier", "floating_hands", "--video", video.string(),
                                "--camera", "ceiling"});
  EXPECT_EQ(bad.exit_code, kExitInputError);
  EXPECT_THAT(bad.err, HasSubstr("ceiling"));
}

TEST(SimCommand, TipEarlyPourSpillsMoreThanCareful) {
  const ltldmp::test::ScratchDir dir;
  const std::string scene = dir.Write("pour.yaml", kSmallPour).string();
  int spilled[2] = {-1, -1};
  const char* styles[2] = {"tip_early", "careful"};
  for (int i = 0; i < 2; ++i) {
    const std::filesystem::path csv = dir.path() / (std::string(styles[i]) + ".csv");
    WriteDemo(scene, csv, 7, styles[i]);
    const CliResult result =
        RunCli({"sim", "--scene", scene, "--trajectory", csv.string(), "--seed", "7", "--carrier",
                "floating_hands", "--hold", "0.5", "--json"});
    ASSERT_EQ(result.exit_code, kExitSuccess) << result.err;
    EXPECT_THAT(result.out, HasSubstr("\"task\":\"pour\""));
    EXPECT_THAT(result.out, HasSubstr("\"completed\":true"));
    EXPECT_EQ(JsonInt(result.out, "balls_total"), 16) << result.out;
    EXPECT_EQ(JsonInt(result.out, "balls_in_container") + JsonInt(result.out, "balls_spilled") +
                  JsonInt(result.out, "balls_in_cup"),
              16)
        << result.out;
    spilled[i] = JsonInt(result.out, "balls_spilled");
  }
  EXPECT_GT(spilled[0], spilled[1])
      << "tip_early spilled " << spilled[0] << ", careful " << spilled[1];
}

TEST(SimCommand, PrintsTheBallCountsOfAPour) {
  const ltldmp::test::ScratchDir dir;
  const std::string scene = dir.Write("pour.yaml", kSmallPour).string();
  const std::filesystem::path csv = dir.path() / "demo.csv";
  WriteDemo(scene, csv, 1, "careful");
  const CliResult result = RunCli({"sim", "--scene", scene, "--trajectory", csv.string(), "--seed",
                                   "1", "--carrier", "floating_hands", "--hold", "0.5"});
  ASSERT_EQ(result.exit_code, kExitSuccess) << result.err;
  EXPECT_THAT(result.out, MatchesRegex("(.|\n)*balls       16: [0-9]+ in the container, [0-9]+ "
                                       "spilled, [0-9]+ in the cup\n(.|\n)*"));
  EXPECT_THAT(result.out, HasSubstr("60 samples over 3 s"));
}

TEST(SimCommand, CarefulDemoPoursIntoTheContainerWithThePr2) {
  // The round trip demo -> sim with the robot: IK, the arm controller and the cup in the gripper.
  const ltldmp::test::ScratchDir dir;
  const std::string scene = dir.Write("pour.yaml", kSmallPour).string();
  const std::filesystem::path csv = dir.path() / "demo.csv";
  WriteDemo(scene, csv, 3, "careful");
  const CliResult result = RunCli({"sim", "--scene", scene, "--trajectory", csv.string(), "--seed",
                                   "3", "--hold", "0.5", "--json"});
  ASSERT_EQ(result.exit_code, kExitSuccess) << result.err;
  EXPECT_THAT(result.out, HasSubstr("\"carrier\":\"pr2\""));
  EXPECT_THAT(result.out, HasSubstr("\"completed\":true"));
  EXPECT_GE(JsonInt(result.out, "balls_in_container"), 15) << result.out;
}

TEST(SimCommand, SameSeedTwiceGivesIdenticalJsonExceptTheWallClock) {
  const ltldmp::test::ScratchDir dir;
  const std::string scene = dir.Write("pour.yaml", kSmallPour).string();
  const std::filesystem::path csv = dir.path() / "demo.csv";
  WriteDemo(scene, csv, 3);
  const std::vector<std::string> args = {
      "sim",       "--scene",        scene,    "--trajectory", csv.string(), "--seed", "3",
      "--carrier", "floating_hands", "--hold", "0.5",          "--json"};
  const CliResult first = RunCli(args);
  const CliResult second = RunCli(args);
  ASSERT_EQ(first.exit_code, kExitSuccess) << first.err;
  ASSERT_EQ(second.exit_code, kExitSuccess) << second.err;
  EXPECT_THAT(first.out, HasSubstr("\"wall_seconds\":"));
  EXPECT_NE(WithoutWallClock(first.out), first.out);  // the regex removed something
  EXPECT_EQ(WithoutWallClock(first.out), WithoutWallClock(second.out));
}

TEST(SimCommand, AnyTrajectoryLengthOfTwoOrMoreRuns) {
  // Not the scene's 100 samples: 3 samples over 2 s, duration from the t column.
  const ltldmp::test::ScratchDir dir;
  const std::filesystem::path csv = dir.Write(
      "short.csv",
      "t,x,y,z,roll,pitch,yaw\n0,0.5,0.3,0.1,0,0,0\n1,0.6,0.1,0.1,0,0,0\n2,0.7,-0.1,0.1,0,0,0\n");
  const CliResult result = RunCli({"sim", "--scene", kReachScene, "--trajectory", csv.string(),
                                   "--carrier", "floating_hands", "--hold", "0", "--json"});
  ASSERT_EQ(result.exit_code, kExitSuccess) << result.err;
  EXPECT_THAT(result.out, HasSubstr("\"samples\":3,\"duration_s\":2,"));
  EXPECT_THAT(result.out, HasSubstr("\"completed\":true"));
}

TEST(SimCommand, MujocoWarningStopsTheRunWithAReasonAndExitZero) {
  // The floating hand jumps 1000 km in 10 ms: the cup's weld blows up the accelerations. As
  // planned: retimed, the hand would take the PR-2's (slower) timing of the same path.
  const ltldmp::test::ScratchDir dir;
  const std::string scene = dir.Write("pour.yaml", kSmallPour).string();
  const std::filesystem::path demo = dir.path() / "demo.csv";
  WriteDemo(scene, demo, 1);
  const std::vector<std::string> lines = ReadLines(demo);
  ASSERT_GE(lines.size(), 2u);
  const std::string csv =
      dir.Write("wild.csv", lines[0] + "\n" + lines[1] + "\n0.01,1e6,0,0,0,0,0\n").string();
  const CliResult text = RunCli({"sim", "--scene", scene, "--trajectory", csv, "--seed", "1",
                                 "--carrier", "floating_hands", "--hold", "0.1", "--execution",
                                 "as_planned"});
  EXPECT_EQ(text.exit_code, kExitSuccess) << text.err;
  EXPECT_EQ(text.err, "");
  EXPECT_THAT(text.out, HasSubstr("run         stopped: MuJoCo warning"));
  EXPECT_THAT(text.out, MatchesRegex("(.|\n)*issues      [1-9][0-9]*\n  sample [0-9]+: MuJoCo "
                                     "warning: (.|\n)*"));
  const CliResult json = RunCli({"sim", "--scene", scene, "--trajectory", csv, "--seed", "1",
                                 "--carrier", "floating_hands", "--hold", "0.1", "--json",
                                 "--execution", "as_planned"});
  EXPECT_EQ(json.exit_code, kExitSuccess) << json.err;
  EXPECT_THAT(json.out, HasSubstr("\"completed\":false,\"stop_reason\":\"MuJoCo warning"));
  EXPECT_THAT(json.out, HasSubstr("\"issues\":[{\"sample\":"));
}

TEST(SimCommand, MissingSceneFileIsAnInputError) {
  const ltldmp::test::ScratchDir dir;
  const std::string scene = (dir.path() / "missing.yaml").string();
  const CliResult result =
      RunCli({"sim", "--scene", scene, "--trajectory", (dir.path() / "t.csv").string()});
  EXPECT_EQ(result.exit_code, kExitInputError);
  EXPECT_THAT(result.err, HasSubstr("error: " + scene));
  EXPECT_EQ(result.out, "");
}

TEST(SimCommand, UnknownSceneKeyNamesFileLineAndColumn) {
  const ltldmp::test::ScratchDir dir;
  const std::string scene =
      dir.Write("pour.yaml", "task: pour\npour:\n  ball_count: 10\n  ball_colour: red\n").string();
  const CliResult demo =
      RunCli({"demo", "--scene", scene, "--out", (dir.path() / "d.csv").string()});
  EXPECT_EQ(demo.exit_code, kExitInputError);
  EXPECT_THAT(demo.err, HasSubstr("error: " + scene + ":4:3: "));
  EXPECT_THAT(demo.err, HasSubstr("ball_colour"));
}

TEST(SimCommand, MalformedTrajectoryNamesFileAndLine) {
  const ltldmp::test::ScratchDir dir;
  const std::string csv =
      dir.Write("bad.csv", "t,x,y,z,roll,pitch,yaw\n0,0.5,0.3,0.1,0,0,0\n1,0.6,0.1,0.1,0,0\n")
          .string();
  const CliResult result = RunCli({"sim", "--scene", kReachScene, "--trajectory", csv});
  EXPECT_EQ(result.exit_code, kExitInputError);
  EXPECT_THAT(result.err, HasSubstr("error: " + csv + ":3: "));
  EXPECT_EQ(result.out, "");
}

TEST(SimCommand, NanInTheTrajectoryNamesFileAndLine) {
  const ltldmp::test::ScratchDir dir;
  const std::string csv =
      dir.Write("nan.csv",
                "t,x,y,z,roll,pitch,yaw\n0,0.5,0.3,0.1,0,0,0\n1,0.6,nan,0.1,0,0,0\n"
                "2,0.7,-0.1,0.1,0,0,0\n")
          .string();
  const CliResult result = RunCli({"sim", "--scene", kReachScene, "--trajectory", csv});
  EXPECT_EQ(result.exit_code, kExitInputError);
  EXPECT_THAT(result.err, HasSubstr("error: " + csv +
                                    ":3:7: column 'y': expected a finite number (no NaN or Inf), "
                                    "got 'nan'"));
}

TEST(SimCommand, MissingTrajectoryFileIsAnInputError) {
  const ltldmp::test::ScratchDir dir;
  const std::string csv = (dir.path() / "missing.csv").string();
  const CliResult result = RunCli({"sim", "--scene", kReachScene, "--trajectory", csv});
  EXPECT_EQ(result.exit_code, kExitInputError);
  EXPECT_THAT(result.err, HasSubstr("error: " + csv + ": cannot open"));
}

TEST(SimCommand, UnknownOptionIsAUsageError) {
  const CliResult result =
      RunCli({"sim", "--scene", kReachScene, "--trajectory", "t.csv", "--speed", "2"});
  EXPECT_EQ(result.exit_code, kExitUsageError);
  EXPECT_THAT(result.err, HasSubstr("--speed"));
}

TEST(SimCommand, UnknownCarrierIsAUsageError) {
  const CliResult result =
      RunCli({"sim", "--scene", kReachScene, "--trajectory", "t.csv", "--carrier", "pr3"});
  EXPECT_EQ(result.exit_code, kExitUsageError);
  EXPECT_THAT(result.err, HasSubstr("expected 'pr2' or 'floating_hands', got 'pr3'"));
}

TEST(SimCommand, UnknownControllerIsAUsageError) {
  const CliResult result = RunCli(
      {"sim", "--scene", kReachScene, "--trajectory", "t.csv", "--controller", "servo"});
  EXPECT_EQ(result.exit_code, kExitUsageError);
  EXPECT_THAT(result.err,
              HasSubstr("expected 'joint_trajectory' or 'position_servo', got 'servo'"));
}

TEST(SimCommand, UnknownExecutionIsAUsageError) {
  const CliResult result = RunCli(
      {"sim", "--scene", kReachScene, "--trajectory", "t.csv", "--execution", "fast"});
  EXPECT_EQ(result.exit_code, kExitUsageError);
  EXPECT_THAT(result.err, HasSubstr("expected 'retimed' or 'as_planned', got 'fast'"));
}

TEST(SimCommand, ThePositionServoLagsTheJointTrajectoryController) {
  const ltldmp::test::ScratchDir dir;
  const std::filesystem::path csv = dir.path() / "demo.csv";
  WriteDemo(kReachScene, csv, 2);
  double error[2];
  const char* controllers[2] = {"joint_trajectory", "position_servo"};
  for (int i = 0; i < 2; ++i) {
    const CliResult result =
        RunCli({"sim", "--scene", kReachScene, "--trajectory", csv.string(), "--seed", "2",
                "--hold", "0", "--controller", controllers[i], "--json"});
    ASSERT_EQ(result.exit_code, kExitSuccess) << result.err;
    const std::string key = "\"max_tracking_error_m\":";
    const size_t at = result.out.find(key);
    ASSERT_NE(at, std::string::npos);
    error[i] = std::stod(result.out.substr(at + key.size()));
  }
  EXPECT_LT(error[0], 0.001);
  EXPECT_GT(error[1], 2.0 * error[0]);
}

TEST(SimCommand, NegativeHoldIsAUsageError) {
  const CliResult result =
      RunCli({"sim", "--scene", kReachScene, "--trajectory", "t.csv", "--hold", "-1"});
  EXPECT_EQ(result.exit_code, kExitUsageError);
  EXPECT_THAT(result.err, HasSubstr("error: --hold: EpisodeOptions.hold_after_s: expected >= 0, "
                                    "got -1"));
}

TEST(SimCommand, MissingTrajectoryOptionIsAUsageError) {
  const CliResult result = RunCli({"sim", "--scene", kReachScene});
  EXPECT_EQ(result.exit_code, kExitUsageError);
  EXPECT_THAT(result.err, HasSubstr("--trajectory"));
}

}  // namespace
}  // namespace ltldmp::experiments
