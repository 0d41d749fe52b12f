#include "tests/experiments/runner/fake_kind.h"

#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace ltldmp::experiments::runner::test {

ExperimentKind FakeKind(std::shared_ptr<FakeProbe> probe) {
  ExperimentKind kind;
  kind.name = "fake";
  kind.help = "a fake kind for tests";
  kind.settings = {
      {"task", SettingType::kString, "avoid", "the task", {"avoid", "patrol", "slow"}},
      {"mode", SettingType::kString, "train", "training mode", {"train", "adversarial"}},
      {"seed", SettingType::kInt, "0", "the seed", {}},
      {"epochs", SettingType::kInt, "3", "epochs", {}},
      {"lr", SettingType::kDouble, "0.5", "learning rate", {}},
      {"verbose", SettingType::kBool, "false", "chatty", {}},
      {"throw_seed", SettingType::kInt, "-1", "the seed whose run throws", {}},
      {"fail_seed", SettingType::kInt, "-1", "the seed whose run fails", {}},
  };
  kind.validate = [](const Settings& settings) {
    if (settings.GetInt("epochs") < 1) settings.Reject("epochs", "at least 1");
  };
  kind.run = [probe](const Settings& settings, const RunContext& context) {
    {
      std::lock_guard<std::mutex> lock(probe->mutex);
      probe->calls.push_back(context.id());
    }
    const int now = ++probe->running;
    int seen = probe->max_running.load();
    while (now > seen && !probe->max_running.compare_exchange_weak(seen, now)) {
    }
    struct Leave {
      FakeProbe* probe;
      ~Leave() { --probe->running; }
    } leave{probe.get()};
    if (probe->on_run) probe->on_run(context);

    const std::int64_t seed = settings.GetInt("seed");
    const std::int64_t epochs = settings.GetInt("epochs");
    if (seed == settings.GetInt("throw_seed")) {
      throw std::runtime_error("fake exception for seed " + std::to_string(seed));
    }
    if (settings.GetBool("verbose")) {
      std::ofstream(context.output_dir() / "note.txt") << context.id() << "\n";
    }
    RunOutput output;
    output.log_header = {"epoch", "loss"};
    for (std::int64_t epoch = 1; epoch <= epochs; ++epoch) {
      output.log_rows.push_back({std::to_string(epoch), std::to_string(1.0 / epoch)});
      context.ReportProgress(static_cast<double>(epoch) / epochs,
                             "epoch " + std::to_string(epoch) + "/" + std::to_string(epochs));
    }
    char score[32];
    std::snprintf(score, sizeof(score), "%.6g",
                  static_cast<double>(seed) * settings.GetDouble("lr") + epochs);
    output.metrics = {{"score", score},
                      {"label", settings.GetString("task") + "/" + settings.GetString("mode")},
                      {"epochs_run", std::to_string(epochs)}};
    if (seed == settings.GetInt("fail_seed")) {
      output.failure = "fake divergence, loss nan at epoch 2";
    }
    return output;
  };
  return kind;
}

}  // namespace ltldmp::experiments::runner::test
