#include "experiments/runner/config.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <clocale>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "experiments/runner/demo_kind.h"
#include "tests/experiments/runner/fake_kind.h"
#include "tests/support/error_message.h"

namespace ltldmp::experiments::runner {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

class ConfigTest : public ::testing::Test {
 protected:
  ExperimentConfig Parse(const std::string& yaml) {
    return ParseExperimentConfig(yaml, "exp.yaml", kinds_);
  }
  // The message and the field() of the ConfigError of parsing `yaml` (a test failure if it
  // parses).
  std::pair<std::string, std::string> Caught(const std::string& yaml) {
    try {
      Parse(yaml);
    } catch (const ConfigError& e) {
      return {e.what(), e.field()};
    }
    ADD_FAILURE() << "parsed without error:\n" << yaml;
    return {"no error", "no error"};
  }
  std::string Error(const std::string& yaml) { return Caught(yaml).first; }
  std::string Field(const std::string& yaml) { return Caught(yaml).second; }

  const std::vector<ExperimentKind> kinds_ = {test::FakeKind(std::make_shared<test::FakeProbe>()),
                                              DemoKind()};
};

// Every message names the same list of the fake kind's settings.
const char kFakeSettings[] = "task, mode, seed, epochs, lr, verbose, throw_seed, fail_seed";

TEST_F(ConfigTest, ParsesAFullFile) {
  const ExperimentConfig config = Parse(R"(name: avoid_sweep
description: the avoid rows
kind: fake
settings:
  epochs: 20
  lr: 0.010
  verbose: true
grid:
  task: [avoid, patrol]
  mode: [train, "adversarial"]
  seed: {from: 3, count: 2}
table:
  group_by: [task, mode]
  columns: [score, seconds]
  reference:
    - {task: avoid, mode: train, score: 0.0272}
)");
  EXPECT_EQ(config.name, "avoid_sweep");
  EXPECT_EQ(config.description, "the avoid rows");
  EXPECT_EQ(config.kind->name, "fake");
  ASSERT_EQ(config.settings.size(), 3u);
  EXPECT_EQ(config.settings[0].name, "epochs");
  EXPECT_EQ(FormatSettingValue(config.settings[1].value.value), "0.01");
  EXPECT_EQ(config.settings[1].value.location.ToString(), "exp.yaml:6:7");
  EXPECT_EQ(std::get<bool>(config.settings[2].value.value), true);
  ASSERT_EQ(config.grid.size(), 3u);
  EXPECT_EQ(config.grid[0].name, "task");
  EXPECT_EQ(config.grid[1].values.size(), 2u);
  EXPECT_EQ(FormatSettingValue(config.grid[1].values[1].value), "adversarial");
  ASSERT_EQ(config.grid[2].values.size(), 2u);
  EXPECT_EQ(FormatSettingValue(config.grid[2].values[0].value), "3");
  EXPECT_EQ(FormatSettingValue(config.grid[2].values[1].value), "4");
  EXPECT_EQ(config.table.group_by, (std::vector<std::string>{"task", "mode"}));
  EXPECT_EQ(config.table.columns, (std::vector<std::string>{"score", "seconds"}));
  ASSERT_EQ(config.table.reference.size(), 1u);
  EXPECT_EQ(config.table.reference[0].group_values, (std::vector<std::string>{"avoid", "train"}));
  EXPECT_EQ(config.table.reference[0].values[0].first, "score");
  EXPECT_EQ(config.table.reference[0].values[0].second, "0.0272");
}

TEST_F(ConfigTest, MinimalFileHasNoGridAndGroupsByTheGrid) {
  const ExperimentConfig config = Parse("name: one\nkind: fake\n");
  EXPECT_TRUE(config.grid.empty());
  EXPECT_TRUE(config.settings.empty());
  EXPECT_TRUE(config.table.group_by.empty());
  const ExperimentConfig swept = Parse("name: s\nkind: fake\ngrid: {seed: [1, 2], lr: [0.1]}\n");
  EXPECT_EQ(swept.table.group_by, (std::vector<std::string>{"seed", "lr"}));
}

TEST_F(ConfigTest, UnknownKeys) {
  EXPECT_EQ(Error("name: x\nkind: fake\ngird:\n  seed: [1, 2]\n"),
            "exp.yaml:3:1: unknown key at the top level: expected one of name, description, kind, "
            "settings, grid, table, got 'gird'");
  EXPECT_EQ(Error("name: x\nkind: fake\ngrid: {seed: [1]}\ntable:\n  group: [seed]\n"),
            "exp.yaml:5:3: unknown key in table: expected one of group_by, columns, reference, "
            "got 'group'");
  EXPECT_EQ(Error("name: x\nkind: fake\ngrid:\n  seed: {from: 1, cout: 2}\n"),
            "exp.yaml:4:19: unknown key in grid setting 'seed': expected one of from, count, got "
            "'cout'");
}

TEST_F(ConfigTest, UnknownSettings) {
  EXPECT_EQ(Error("name: x\nkind: fake\nsettings:\n  sed: 3\n"),
            std::string("exp.yaml:4:3: unknown setting of kind 'fake' in settings: expected one "
                        "of ") +
                kFakeSettings + ", got 'sed'");
  EXPECT_EQ(Error("name: x\nkind: fake\ngrid:\n  seeds: [1, 2]\n"),
            std::string("exp.yaml:4:3: unknown setting of kind 'fake' in grid: expected one of ") +
                kFakeSettings + ", got 'seeds'");
  EXPECT_EQ(Error("name: x\nkind: fake\ntable:\n  group_by: [task, moed]\n"),
            std::string("exp.yaml:4:20: unknown setting of kind 'fake' in table.group_by: "
                        "expected one of ") +
                kFakeSettings + ", got 'moed'");
}

TEST_F(ConfigTest, UnknownOrMissingKind) {
  EXPECT_EQ(Error("name: x\nkind: fak\n"),
            "exp.yaml:2:7: unknown experiment kind: expected one of fake, demo, got 'fak'");
  EXPECT_EQ(Error("name: x\n"),
            "exp.yaml:1:1: experiment file: expected a 'kind' (one of fake, demo), got none");
  EXPECT_EQ(Error("kind: fake\n"),
            "exp.yaml:1:1: experiment file: expected a 'name' (it names the results folder), got "
            "none");
  EXPECT_EQ(Error("name: my sweep\nkind: fake\n"),
            "exp.yaml:1:7: name: expected letters, digits, '_', '-', '.' and no leading '.' (it "
            "names the results folder), got 'my sweep'");
}

TEST_F(ConfigTest, WrongTypes) {
  EXPECT_EQ(Error("name: x\nkind: fake\nsettings:\n  epochs: ten\n"),
            "exp.yaml:4:11: setting 'epochs': expected an integer, got 'ten'");
  EXPECT_EQ(Error("name: x\nkind: fake\nsettings:\n  epochs: \"3\"\n"),
            "exp.yaml:4:11: setting 'epochs': expected an integer, got the quoted string '3' "
            "(write numbers and true/false without quotes)");
  EXPECT_EQ(Error("name: x\nkind: fake\nsettings:\n  verbose: yes\n"),
            "exp.yaml:4:12: setting 'verbose': expected true or false, got 'yes'");
  EXPECT_EQ(Error("name: x\nkind: fake\ngrid:\n  lr: [0.1, fast]\n"),
            "exp.yaml:4:13: setting 'lr': expected a finite number, got 'fast'");
  EXPECT_EQ(Error("name: x\nkind: fake\nsettings:\n  lr: [0.1, 0.2]\n"),
            "exp.yaml:4:7: setting 'lr': expected a single double value (lists of values belong "
            "under grid), got a list");
  EXPECT_EQ(Error("name: x\nkind: fake\ngrid:\n  seed: 3\n"),
            "exp.yaml:4:9: grid setting 'seed': expected a non-empty list of values or {from: A, "
            "count: N}, got '3'");
  EXPECT_EQ(Error("name: x\nkind: fake\ngrid:\n  task: {from: 1, count: 2}\n"),
            "exp.yaml:4:9: grid setting 'task': expected a non-empty list of values, got a map");
  EXPECT_EQ(Error("name: x\nkind: fake\ngrid:\n  seed: {from: a, count: 2}\n"),
            "exp.yaml:4:16: grid setting 'seed' from: expected an integer, got 'a'");
  EXPECT_EQ(Error("name: x\nkind: fake\nsettings:\n"),
            "exp.yaml:3:1: settings: expected a map of setting: value, got nothing");
  EXPECT_EQ(Error("- name\n- kind\n"),
            "exp.yaml:1:1: experiment file: expected a map with keys name, description, kind, "
            "settings, grid, table, got a list");
}

TEST_F(ConfigTest, BadChoices) {
  EXPECT_EQ(Error("name: x\nkind: fake\nsettings:\n  task: avod\n"),
            "exp.yaml:4:9: setting 'task': expected one of avoid, patrol, slow, got 'avod'");
  EXPECT_EQ(Error("name: x\nkind: fake\ngrid:\n  mode: [train, adverserial]\n"),
            "exp.yaml:4:17: setting 'mode': expected one of train, adversarial, got 'adverserial'");
}

TEST_F(ConfigTest, EmptyGrids) {
  EXPECT_EQ(Error("name: x\nkind: fake\ngrid:\n  seed: []\n"),
            "exp.yaml:4:9: grid setting 'seed': expected a non-empty list of values or {from: A, "
            "count: N}, got an empty list");
  EXPECT_EQ(Error("name: x\nkind: fake\ngrid: {}\n"),
            "exp.yaml:3:7: grid: expected at least one setting with a list of values (omit grid "
            "for a single run), got an empty map");
  EXPECT_EQ(Error("name: x\nkind: fake\ngrid:\n"),
            "exp.yaml:3:1: grid: expected a map of setting: [values], got nothing");
  EXPECT_EQ(Error("name: x\nkind: fake\ngrid:\n  seed: {from: 1, count: 0}\n"),
            "exp.yaml:4:9: grid setting 'seed' count: expected 1 <= count <= 1000000, got 0");
  EXPECT_EQ(Error("name: x\nkind: fake\ngrid:\n  seed: {from: 1}\n"),
            "exp.yaml:4:9: grid setting 'seed': expected {from: A, count: N}, got no 'count'");
}

TEST_F(ConfigTest, SettingInBothSettingsAndGrid) {
  EXPECT_EQ(Error("name: x\nkind: fake\nsettings:\n  seed: 1\ngrid:\n  seed: [1, 2]\n"),
            "exp.yaml:6:3: setting 'seed': expected each setting in settings or in grid, not "
            "both, got it in both (in settings at line 4, column 3)");
}

TEST_F(ConfigTest, DuplicateKeysAndValues) {
  EXPECT_EQ(Error("name: x\nkind: fake\nkind: demo\n"),
            "exp.yaml:3:1: experiment file: expected each key once, got 'kind' again (first at "
            "line 2, column 1)");
  EXPECT_EQ(Error("name: x\nkind: fake\nsettings:\n  lr: 0.1\n  lr: 0.2\n"),
            "exp.yaml:5:3: settings: expected each key once, got 'lr' again (first at line 4, "
            "column 3)");
  EXPECT_EQ(Error("name: x\nkind: fake\ngrid:\n  seed: [1, 2, 01]\n"),
            "exp.yaml:4:16: grid setting 'seed': expected distinct values, got '1' again (first at "
            "line 4, column 10)");
  EXPECT_EQ(Error("name: x\nkind: fake\ngrid: {seed: [1]}\ntable:\n  columns: [score, score]\n"),
            "exp.yaml:5:20: table.columns: expected each name once, got 'score' again (first at "
            "line 5, column 13)");
}

TEST_F(ConfigTest, DuplicateKeysAtEveryLevel) {
  EXPECT_EQ(Error("name: x\nkind: fake\ngrid:\n  seed: [1]\n  seed: [2]\n"),
            "exp.yaml:5:3: grid: expected each key once, got 'seed' again (first at line 4, "
            "column 3)");
  EXPECT_EQ(Error("name: x\nkind: fake\ngrid:\n  seed: {from: 1, count: 2, from: 3}\n"),
            "exp.yaml:4:29: grid setting 'seed': expected each key once, got 'from' again (first "
            "at line 4, column 10)");
  EXPECT_EQ(Error("name: x\nkind: fake\ngrid: {seed: [1]}\ntable:\n  columns: [score]\n"
                  "  columns: [seconds]\n"),
            "exp.yaml:6:3: table: expected each key once, got 'columns' again (first at line 5, "
            "column 3)");
  EXPECT_EQ(Error("name: x\nkind: fake\ngrid: {task: [avoid]}\ntable:\n  columns: [score]\n"
                  "  reference:\n    - {task: avoid, score: 1, score: 2}\n"),
            "exp.yaml:7:31: table.reference entry: expected each key once, got 'score' again "
            "(first at line 7, column 21)");
  // Flow maps too, and the field path names the map.
  EXPECT_EQ(Field("name: x\nkind: fake\nsettings: {lr: 0.1, lr: 0.2}\n"), "settings");
  EXPECT_EQ(Field("name: x\nname: y\nkind: fake\n"), "");
}

TEST_F(ConfigTest, ErrorsCarryTheFieldPath) {
  EXPECT_EQ(Field("name: x\nkind: fake\nsettings:\n  epochs: ten\n"), "settings.epochs");
  EXPECT_EQ(Field("name: x\nkind: fake\ngrid:\n  lr: [0.1, fast]\n"), "settings.lr");
  EXPECT_EQ(Field("name: x\nkind: fake\ngrid:\n  seed: {from: a, count: 2}\n"),
            "grid.seed.from");
  EXPECT_EQ(Field("name: x\nkind: fake\ngrid:\n  seed: {from: 1, count: 0}\n"),
            "grid.seed.count");
  EXPECT_EQ(Field("name: x\nkind: fake\ngrid:\n  seeds: [1]\n"), "grid.seeds");
  EXPECT_EQ(Field("name: x\nkind: fak\n"), "kind");
  EXPECT_EQ(Field("name: x\nkind: fake\ntable:\n  colums: [a]\n"), "table.colums");
  EXPECT_EQ(Field("name: x\nkind: fake\ntable:\n  columns: [seed]\n"), "table.columns");
  EXPECT_EQ(Field("name: x\nkind: fake\nsettings:\n  task: avod\n"), "settings.task");
  EXPECT_EQ(Field("name: x\nkind: fake\ngrid:\n  seed: [1, 1]\n"), "grid.seed");
}

TEST_F(ConfigTest, NumbersIgnoreTheLocale) {
  // A comma decimal is not a number in a YAML file, whatever LC_NUMERIC says.
  EXPECT_EQ(Error("name: x\nkind: fake\nsettings:\n  lr: 0,5\n"),
            "exp.yaml:4:7: setting 'lr': expected a finite number, got '0,5'");
  const char* previous = std::setlocale(LC_NUMERIC, nullptr);
  const std::string saved = previous == nullptr ? "C" : previous;
  if (std::setlocale(LC_NUMERIC, "de_DE.UTF-8") == nullptr &&
      std::setlocale(LC_NUMERIC, "de_DE") == nullptr) {
    GTEST_SKIP() << "no de_DE locale installed";
  }
  const ExperimentConfig config = Parse("name: x\nkind: fake\nsettings:\n  lr: 0.25\n");
  const std::string comma = Error("name: x\nkind: fake\nsettings:\n  lr: 0,25\n");
  std::setlocale(LC_NUMERIC, saved.c_str());
  EXPECT_EQ(std::get<double>(config.settings[0].value.value), 0.25);
  EXPECT_EQ(comma, "exp.yaml:4:7: setting 'lr': expected a finite number, got '0,25'");
}

TEST_F(ConfigTest, TableErrors) {
  const std::string head = "name: x\nkind: fake\ngrid: {task: [avoid], seed: [1, 2]}\ntable:\n";
  EXPECT_EQ(Error(head + "  group_by: [task]\n  columns: [seed]\n"),
            "exp.yaml:6:13: table.columns: expected a metric of the runs or 'seconds', got 'seed' "
            "(a setting; group by it instead)");
  EXPECT_EQ(
      Error(head + "  group_by: [task]\n  columns: [score]\n  reference:\n    - {score: 1}\n"),
      "exp.yaml:8:7: table.reference entry: expected a value for every group_by setting "
      "(task), got no 'task'");
  EXPECT_EQ(Error(head + "  group_by: [task]\n  columns: [score]\n  reference:\n"
                         "    - {task: avoid, scor: 1}\n"),
            "exp.yaml:8:21: unknown key in table.reference entry: expected a group_by setting or a "
            "table column (task, score), got 'scor'");
  EXPECT_EQ(Error(head + "  group_by: [task]\n  reference:\n    - {task: avoid, score: 1}\n"),
            "exp.yaml:7:21: unknown key in table.reference entry: expected a group_by setting "
            "(task); reference values need table.columns to name their column, got 'score'");
  EXPECT_EQ(Error(head + "  group_by: [task]\n  columns: [score]\n  reference:\n"
                         "    - {task: avoid, score: 1}\n    - {task: avoid, score: 2}\n"),
            "exp.yaml:9:7: table.reference: expected one entry per group, got a second entry for "
            "the group of line 8, column 7");
  EXPECT_EQ(Error(head + "  group_by: [task]\n  columns: [score]\n  reference:\n"
                         "    - {task: avod, score: 1}\n"),
            "exp.yaml:8:14: setting 'task': expected one of avoid, patrol, slow, got 'avod'");
}

TEST_F(ConfigTest, DeclaredMetricsCheckTableColumnsWhenLoading) {
  EXPECT_EQ(Error("name: x\nkind: demo\ntable:\n  columns: [final_los]\n"),
            "exp.yaml:4:13: table.columns: expected a metric of kind 'demo' (final_loss, "
            "slope_error, intercept_error) or 'seconds', got 'final_los'");
}

TEST_F(ConfigTest, InvalidYamlAndDocuments) {
  EXPECT_THAT(Error("name: x\nkind: fake\ngrid:\n  seed: [1, 2\n"), StartsWith("exp.yaml:"));
  EXPECT_THAT(Error("name: x\nkind: fake\ngrid:\n  seed: [1, 2\n"), HasSubstr(": invalid YAML: "));
  EXPECT_EQ(Error(""),
            "exp.yaml:1:1: experiment file: expected a map with keys name, description, "
            "kind, settings, grid, table, got an empty file");
  EXPECT_EQ(Error("name: x\nkind: fake\n---\nname: y\n"),
            "exp.yaml:4:1: experiment file: expected one YAML document, got 2 documents");
}

TEST_F(ConfigTest, LoadNamesAMissingFile) {
  try {
    LoadExperimentConfig("/nonexistent/exp.yaml", kinds_);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              "/nonexistent/exp.yaml: cannot read the experiment file: expected a readable YAML "
              "file, got No such file or directory");
  }
  ::ltldmp::test::ScratchDir scratch;
  const auto path = scratch.Write("e.yaml", "name: e\nkind: fake\n");
  const ExperimentConfig config = LoadExperimentConfig(path, kinds_);
  EXPECT_EQ(config.text, "name: e\nkind: fake\n");
  EXPECT_EQ(config.file, path.string());
}

}  // namespace
}  // namespace ltldmp::experiments::runner
