#include "experiments/runner/settings.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "tests/support/error_message.h"

namespace ltldmp::experiments::runner {
namespace {

using ::testing::HasSubstr;

const SourceLocation kWhere{"exp.yaml", 4, 9, ""};

std::string ParseError(const SettingSpec& spec, const std::string& text, bool plain = true) {
  return ::ltldmp::test::ThrowMessage<ConfigError>(
      [&] { ParseSettingValue(spec, text, plain, kWhere); });
}

TEST(ParseSettingValue, ParsesEachTypeToItsCanonicalText) {
  const SettingSpec integer{"seed", SettingType::kInt, "0", "", {}};
  const SettingSpec real{"lr", SettingType::kDouble, "0", "", {}};
  const SettingSpec text{"task", SettingType::kString, "", "", {}};
  const SettingSpec flag{"on", SettingType::kBool, "false", "", {}};
  EXPECT_EQ(FormatSettingValue(ParseSettingValue(integer, "007", true, kWhere)), "7");
  EXPECT_EQ(FormatSettingValue(ParseSettingValue(integer, "-12", true, kWhere)), "-12");
  EXPECT_EQ(FormatSettingValue(ParseSettingValue(integer, "+3", true, kWhere)), "3");
  EXPECT_EQ(FormatSettingValue(ParseSettingValue(real, "0.50", true, kWhere)), "0.5");
  EXPECT_EQ(FormatSettingValue(ParseSettingValue(real, "1e-3", true, kWhere)), "0.001");
  EXPECT_EQ(FormatSettingValue(ParseSettingValue(real, "2", true, kWhere)), "2");
  EXPECT_EQ(FormatSettingValue(ParseSettingValue(real, "0.1", true, kWhere)), "0.1");
  EXPECT_EQ(FormatSettingValue(ParseSettingValue(text, "avoid", true, kWhere)), "avoid");
  EXPECT_EQ(FormatSettingValue(ParseSettingValue(text, "3", false, kWhere)), "3");
  EXPECT_EQ(FormatSettingValue(ParseSettingValue(flag, "True", true, kWhere)), "true");
  EXPECT_EQ(FormatSettingValue(ParseSettingValue(flag, "false", true, kWhere)), "false");
  EXPECT_EQ(std::get<double>(ParseSettingValue(real, "0.1", true, kWhere)), 0.1);
}

TEST(ParseSettingValue, WrongTypeNamesTheLocationExpectedAndGot) {
  const SettingSpec integer{"seed", SettingType::kInt, "0", "", {}};
  const SettingSpec real{"lr", SettingType::kDouble, "0", "", {}};
  const SettingSpec flag{"on", SettingType::kBool, "false", "", {}};
  EXPECT_EQ(ParseError(integer, "ten"),
            "exp.yaml:4:9: setting 'seed': expected an integer, got 'ten'");
  EXPECT_EQ(ParseError(integer, "1.5"),
            "exp.yaml:4:9: setting 'seed': expected an integer, got '1.5'");
  EXPECT_EQ(ParseError(integer, "99999999999999999999"),
            "exp.yaml:4:9: setting 'seed': expected an integer, got '99999999999999999999'");
  EXPECT_EQ(ParseError(integer, "3", false),
            "exp.yaml:4:9: setting 'seed': expected an integer, got the quoted string '3' (write "
            "numbers and true/false without quotes)");
  EXPECT_EQ(ParseError(real, "fast"),
            "exp.yaml:4:9: setting 'lr': expected a finite number, got 'fast'");
  EXPECT_EQ(ParseError(real, "0,5"),
            "exp.yaml:4:9: setting 'lr': expected a finite number, got '0,5'");
  EXPECT_EQ(ParseError(real, "1e999"),
            "exp.yaml:4:9: setting 'lr': expected a finite number, got '1e999'");
  EXPECT_EQ(ParseError(integer, "+-3"),
            "exp.yaml:4:9: setting 'seed': expected an integer, got '+-3'");
  EXPECT_EQ(ParseError(real, "inf"),
            "exp.yaml:4:9: setting 'lr': expected a finite number, got 'inf'");
  EXPECT_EQ(ParseError(flag, "yes"),
            "exp.yaml:4:9: setting 'on': expected true or false, got 'yes'");
}

TEST(ParseSettingValue, ChoicesCompareCanonicalValues) {
  const SettingSpec task{"task", SettingType::kString, "avoid", "", {"avoid", "patrol"}};
  const SettingSpec rate{"rate", SettingType::kDouble, "0.5", "", {"0.5", "1"}};
  EXPECT_EQ(ParseError(task, "avod"),
            "exp.yaml:4:9: setting 'task': expected one of avoid, patrol, got 'avod'");
  EXPECT_EQ(FormatSettingValue(ParseSettingValue(rate, "0.50", true, kWhere)), "0.5");
  EXPECT_EQ(FormatSettingValue(ParseSettingValue(rate, "1.0", true, kWhere)), "1");
  EXPECT_EQ(ParseError(rate, "2"), "exp.yaml:4:9: setting 'rate': expected one of 0.5, 1, got '2'");
}

Settings Example() {
  return Settings({{"seed", SettingType::kInt, std::int64_t{3}, kWhere},
                   {"lr", SettingType::kDouble, 0.25, SourceLocation{"exp.yaml", 5, 7, ""}},
                   {"task", SettingType::kString, std::string("avoid"),
                    SourceLocation{"", 0, 0, "the default of setting 'task' of kind 'fake'"}},
                   {"on", SettingType::kBool, true, kWhere}});
}

TEST(Settings, TypedGettersReturnTheValues) {
  const Settings settings = Example();
  EXPECT_EQ(settings.GetInt("seed"), 3);
  EXPECT_EQ(settings.GetDouble("lr"), 0.25);
  EXPECT_EQ(settings.GetString("task"), "avoid");
  EXPECT_TRUE(settings.GetBool("on"));
  EXPECT_EQ(settings.Text("lr"), "0.25");
  EXPECT_EQ(settings.Location("lr").ToString(), "exp.yaml:5:7");
  EXPECT_EQ(settings.Location("task").ToString(), "the default of setting 'task' of kind 'fake'");
}

TEST(Settings, WrongGetterIsABugThatNamesTheValuesLocation) {
  const Settings settings = Example();
  EXPECT_DEATH(settings.GetDouble("seed"),
               "exp.yaml:4:9: setting 'seed' is declared int by its experiment kind, which read "
               "it with the wrong getter: expected GetInt, got GetDouble");
  EXPECT_DEATH(settings.GetInt("sed"),
               "setting 'sed', which it does not declare \\(its settings: seed, lr, task, on\\)");
}

TEST(Settings, RejectGivesAKindsOwnCheckTheSameMessageShape) {
  const Settings settings = Example();
  try {
    settings.Reject("lr", "a number in (0.5, 1]");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              "exp.yaml:5:7: setting 'lr': expected a number in (0.5, 1], got '0.25'");
  }
}

TEST(Settings, ErrorsCarryTheSettingAsField) {
  const Settings settings = Example();
  try {
    settings.Reject("lr", "a number in (0.5, 1]");
    FAIL() << "no error";
  } catch (const base::InputError& e) {
    // A ConfigError is an InputError: the command line reports both the same way.
    ASSERT_NE(dynamic_cast<const ConfigError*>(&e), nullptr);
    EXPECT_EQ(static_cast<const ConfigError&>(e).field(), "settings.lr");
  }
  try {
    ParseSettingValue(SettingSpec{"seed", SettingType::kInt, "0", "", {}}, "x", true, kWhere);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "settings.seed");
  }
}

std::string RequireError(const Settings& settings, const std::string& name,
                         const IntegerRange& integers, const NumberRange& numbers) {
  try {
    if (name == "seed") {
      settings.RequireIn(name, integers);
    } else {
      settings.RequireIn(name, numbers);
    }
  } catch (const ConfigError& e) {
    return std::string(e.what()) + " [" + e.field() + "]";
  }
  return "no error";
}

TEST(Settings, RequireInChecksBothEndsOfTheRange) {
  const Settings settings = Example();  // seed 3, lr 0.25
  EXPECT_EQ(RequireError(settings, "seed", {0, 3}, {}), "no error");
  EXPECT_EQ(RequireError(settings, "seed", {4, 10}, {}),
            "exp.yaml:4:9: setting 'seed': expected an integer from 4 to 10, got '3' "
            "[settings.seed]");
  EXPECT_EQ(RequireError(settings, "seed", {0, 2}, {}),
            "exp.yaml:4:9: setting 'seed': expected an integer from 0 to 2, got '3' "
            "[settings.seed]");
  EXPECT_EQ(RequireError(settings, "lr", {}, {0.25, 1}), "no error");
  EXPECT_EQ(RequireError(settings, "lr", {}, {0.25, 1, true}),
            "exp.yaml:5:7: setting 'lr': expected a number > 0.25 and <= 1, got '0.25' "
            "[settings.lr]");
  EXPECT_EQ(RequireError(settings, "lr", {}, {0, 0.1}),
            "exp.yaml:5:7: setting 'lr': expected a number from 0 to 0.1, got '0.25' "
            "[settings.lr]");
}

enum class Task { kAvoid, kPatrol };
constexpr Named<Task> kTasks[] = {{"avoid", Task::kAvoid}, {"patrol", Task::kPatrol}};

TEST(Settings, GetEnumReadsThroughTheNameTableAndRefusesOtherNames) {
  EXPECT_EQ(Example().GetEnum("task", kTasks), Task::kAvoid);
  EXPECT_EQ(NamesOf(kTasks), (std::vector<std::string>{"avoid", "patrol"}));
  const Settings other({{"task", SettingType::kString, std::string("slow"), kWhere}});
  try {
    other.GetEnum("task", kTasks);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              "exp.yaml:4:9: setting 'task': expected one of avoid, patrol, got 'slow'");
    EXPECT_EQ(e.field(), "settings.task");
  }
}

}  // namespace
}  // namespace ltldmp::experiments::runner
