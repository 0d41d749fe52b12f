#include "experiments/runner/experiment_kind.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>
#include <string>

#include "tests/experiments/runner/fake_kind.h"
#include "tests/support/error_message.h"

namespace ltldmp::experiments::runner {
namespace {

using ::testing::HasSubstr;

ExperimentKind Minimal() {
  ExperimentKind kind;
  kind.name = "minimal";
  kind.settings = {{"seed", SettingType::kInt, "0", "", {}}};
  kind.run = [](const Settings&, const RunContext&) { return RunOutput{}; };
  return kind;
}

TEST(ValidateKind, AcceptsTheFakeKind) {
  EXPECT_NO_THROW(ValidateKind(test::FakeKind(std::make_shared<test::FakeProbe>())));
  EXPECT_NO_THROW(ValidateKind(Minimal()));
}

// A malformed kind is a bug in its code: the process stops with a message naming the field.
void ExpectBadKind(const ExperimentKind& kind, const std::string& message) {
  EXPECT_DEATH(ValidateKind(kind), message) << message;
}

TEST(ValidateKind, NamesTheBadField) {
  ExperimentKind kind = Minimal();
  kind.settings[0].default_value = "zero";
  ExpectBadKind(kind,
                "experiment kind 'minimal': the default of setting 'seed' of kind 'minimal': "
                "setting 'seed': expected an integer, got 'zero'");
  kind = Minimal();
  kind.settings.push_back(kind.settings[0]);
  ExpectBadKind(kind, "experiment kind 'minimal': setting 'seed' is declared twice");
  kind = Minimal();
  kind.settings[0].name = "status";
  ExpectBadKind(kind,
                "experiment kind 'minimal': setting name 'status' is a column the runner adds");
  kind = Minimal();
  kind.settings[0].name = "Seed";
  ExpectBadKind(kind, "setting name 'Seed': expected \\[a-z\\]\\[a-z0-9_\\]\\*");
  kind = Minimal();
  kind.settings[0].choices = {"1", "2"};
  ExpectBadKind(kind, "expected one of 1, 2, got '0'");
  kind = Minimal();
  kind.run = nullptr;
  ExpectBadKind(kind, "experiment kind 'minimal': run: expected a function, got none");
  kind = Minimal();
  kind.metrics = {"seed"};
  ExpectBadKind(kind, "metric 'seed': expected a unique name");
}

TEST(ValidateKinds, RejectsTwoKindsOfOneName) {
  EXPECT_DEATH(ValidateKinds({Minimal(), Minimal()}),
               "experiment kind 'minimal': two kinds have this name");
}

TEST(RunContext, CreatesTheOutputFolderOnFirstUseAndForwardsProgress) {
  ::ltldmp::test::ScratchDir scratch;
  const std::filesystem::path folder = scratch.path() / "files" / "seed=1";
  double fraction = -1;
  std::string text;
  const RunContext context("seed=1", 4, folder, [&](double f, const std::string& t) {
    fraction = f;
    text = t;
  });
  EXPECT_EQ(context.id(), "seed=1");
  EXPECT_EQ(context.index(), 4);
  EXPECT_FALSE(std::filesystem::exists(folder));
  EXPECT_EQ(context.output_dir(), folder);
  EXPECT_TRUE(std::filesystem::is_directory(folder));
  context.ReportProgress(0.25, "epoch 1/4");
  EXPECT_EQ(fraction, 0.25);
  EXPECT_EQ(text, "epoch 1/4");
  const RunContext silent("seed=1", 0, folder, nullptr);
  EXPECT_NO_THROW(silent.ReportProgress(1, "done"));
}

}  // namespace
}  // namespace ltldmp::experiments::runner
