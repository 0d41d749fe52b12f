#include "experiments/runner/demo_kind.h"

#include <chrono>
#include <cmath>
#include <cstdint>
#include <random>
#include <thread>

#include "base/format_number.h"
#include "base/uniform.h"

namespace ltldmp::experiments::runner {
namespace {

// The data's loss starts near 5; a million means the iteration is blowing up.
constexpr double kDivergedLoss = 1e6;

std::string Format(double value) { return base::FormatSignificant(value, 6); }

RunOutput RunDemo(const Settings& settings, const RunContext& context) {
  std::mt19937_64 random(static_cast<std::uint64_t>(settings.GetInt("seed")));
  const int samples = static_cast<int>(settings.GetInt("samples"));
  const int epochs = static_cast<int>(settings.GetInt("epochs"));
  const double noise = settings.GetDouble("noise");
  const double rate = settings.GetDouble("learning_rate");
  const bool momentum = settings.GetString("optimizer") == "momentum";
  const auto sleep = std::chrono::milliseconds(settings.GetInt("sleep_ms"));

  std::vector<double> x(samples), y(samples);
  for (int i = 0; i < samples; ++i) {
    x[i] = 2 * base::UniformUnit(random) - 1;
    y[i] = 2 * x[i] + 1 + noise * (2 * base::UniformUnit(random) - 1);
  }
  RunOutput output;
  output.log_header = {"epoch", "loss"};
  double slope = 0, intercept = 0, velocity_slope = 0, velocity_intercept = 0, loss = 0;
  for (int epoch = 1; epoch <= epochs; ++epoch) {
    double grad_slope = 0, grad_intercept = 0;
    loss = 0;
    for (int i = 0; i < samples; ++i) {
      const double residual = slope * x[i] + intercept - y[i];
      loss += residual * residual / samples;
      grad_slope += 2 * residual * x[i] / samples;
      grad_intercept += 2 * residual / samples;
    }
    output.log_rows.push_back({std::to_string(epoch), Format(loss)});
    if (!std::isfinite(loss) || loss > kDivergedLoss) {
      // An expected numerical failure: recorded as a failed run with its reason.
      output.failure = "loss diverged at epoch " + std::to_string(epoch) + " (learning_rate " +
                       Format(rate) + " is too large)";
      break;
    }
    const double beta = momentum ? 0.9 : 0.0;
    velocity_slope = beta * velocity_slope - rate * grad_slope;
    velocity_intercept = beta * velocity_intercept - rate * grad_intercept;
    slope += velocity_slope;
    intercept += velocity_intercept;
    context.ReportProgress(static_cast<double>(epoch) / epochs,
                           "epoch " + std::to_string(epoch) + "/" + std::to_string(epochs));
    if (sleep.count() > 0) std::this_thread::sleep_for(sleep);
  }
  output.metrics = {{"final_loss", Format(loss)},
                    {"slope_error", Format(std::abs(slope - 2))},
                    {"intercept_error", Format(std::abs(intercept - 1))}};
  return output;
}

void ValidateDemo(const Settings& settings) {
  if (settings.GetInt("samples") < 1) settings.Reject("samples", "at least 1");
  if (settings.GetInt("samples") > 1000000) settings.Reject("samples", "at most 1000000");
  if (settings.GetInt("epochs") < 1) settings.Reject("epochs", "at least 1");
  if (settings.GetDouble("noise") < 0) settings.Reject("noise", "a number >= 0");
  if (settings.GetDouble("learning_rate") <= 0) settings.Reject("learning_rate", "a number > 0");
  if (settings.GetInt("sleep_ms") < 0) settings.Reject("sleep_ms", "at least 0");
}

}  // namespace

ExperimentKind DemoKind() {
  ExperimentKind kind;
  kind.name = "demo";
  kind.help = "fit y = 2x + 1 to noisy samples by gradient descent (tries the runner; no robot)";
  kind.settings = {
      {"seed", SettingType::kInt, "0", "seed of the samples", {}},
      {"samples", SettingType::kInt, "32", "number of (x, y) samples, x uniform in [-1, 1]", {}},
      {"noise", SettingType::kDouble, "0.1", "y noise amplitude (uniform in [-noise, noise])", {}},
      {"epochs", SettingType::kInt, "100", "gradient steps", {}},
      {"learning_rate", SettingType::kDouble, "0.1", "step size; above about 1 it diverges", {}},
      {"optimizer",
       SettingType::kString,
       "gd",
       "plain gradient descent or heavy-ball momentum",
       {"gd", "momentum"}},
      {"sleep_ms", SettingType::kInt, "0", "pause per epoch in ms, to watch the progress line", {}},
  };
  kind.metrics = {"final_loss", "slope_error", "intercept_error"};
  kind.run = RunDemo;
  kind.validate = ValidateDemo;
  return kind;
}

}  // namespace ltldmp::experiments::runner
