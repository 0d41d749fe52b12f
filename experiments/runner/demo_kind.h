#pragma once
// A tiny, self-contained experiment kind for trying the runner without training anything:
// fitting y = 2x + 1 to noisy samples by gradient descent. It exercises everything a real kind
// does (seeded randomness, a per-epoch log, progress reports, a genuine failure when the
// learning rate makes the loss diverge), so `ltldmp run experiments/runner/examples/demo.yaml`
// shows a whole sweep in a second, and a cluster setup can be tested cheaply.

#include "experiments/runner/experiment_kind.h"

namespace ltldmp::experiments::runner {

// Settings: seed, samples, noise, epochs, learning_rate, optimizer (gd|momentum), sleep_ms.
// Metrics: final_loss, slope_error, intercept_error.
ExperimentKind DemoKind();

}  // namespace ltldmp::experiments::runner
