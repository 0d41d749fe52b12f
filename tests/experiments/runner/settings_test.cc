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
  EXPECT_EQ(ParseError(real, "fast"), "exp.yaml:4:9: setting 'lr': expected a number, got 'fast'");
  EXPECT_EQ(ParseError(real, "inf"),
            "exp.yaml:4:9: setting 'lr': expected a finite number (no NaN or Inf), got 'inf'");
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

TEST(Settings, WrongGetterNamesTheValuesLocation) {
  const Settings settings = Example();
  try {
    settings.GetDouble("seed");
    FAIL() << "no error";
  } catch (const std::logic_error& e) {
    EXPECT_EQ(std::string(e.what()),
              "exp.yaml:4:9: setting 'seed' is declared int by its experiment kind, which read "
              "it with the wrong getter: expected GetInt, got GetDouble");
  }
  try {
    settings.GetInt("sed");
    FAIL() << "no error";
  } catch (const std::logic_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("setting 'sed', which it does not declare (its settings: "
                                    "seed, lr, task, on)"));
  }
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

}  // namespace
}  // namespace ltldmp::experiments::runner
