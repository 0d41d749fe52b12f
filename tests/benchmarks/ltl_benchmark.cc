// Speed of the temporal-logic loss (learn/ltl): soft loss, soft loss + full gradient (the
// adjoint pass) and the Boolean verdict, for the paper's four 2-D specifications on smooth
// curves from (0, 0) to (1, 1), at T = 100 (the paper's length) and T = 10,000, one trace and
// a batch of 32. Two more families show that the cost is linear in T for a nested formula
// (`G(q >= 0 -> F(q <= 0.5))`) and a top-level strong until. Every trace comes from a fixed
// seed, so two runs time the same work.
//
// Counters: items_per_second = trajectories per second; per_traj = time per trajectory;
// per_sample = time per sample of one trajectory; loss = soft loss of the first trace (a
// sanity check that the benchmark evaluates something meaningful). The Semantics/ family times
// each signed robustness semantics (learn/ltl/semantics.h) beside the loss.

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <exception>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "learn/ltl/compile.h"
#include "learn/ltl/evaluate.h"

namespace ltldmp::learn::ltl {
namespace {

constexpr std::uint32_t kSeed = 20200712;
constexpr double kPi = 3.14159265358979323846;

// What one benchmark times.
enum class Mode {
  kLossAndGradient,       // Evaluator::LossAndGradient, one Evaluator reused over the batch
  kLoss,                  // Evaluator::Loss
  kSatisfied,             // Evaluator::Satisfied
  kLossAndGradientBatch,  // the LossAndGradientBatch convenience function
};

const char* ModeName(Mode mode) {
  switch (mode) {
    case Mode::kLossAndGradient:
      return "LossAndGradient";
    case Mode::kLoss:
      return "Loss";
    case Mode::kSatisfied:
      return "Satisfied";
    case Mode::kLossAndGradientBatch:
      return "LossAndGradientBatch";
  }
  return "?";
}

// Uniform in [lo, hi) from the raw 32-bit output of mt19937, whose sequence the standard fixes
// (std::uniform_real_distribution is not the same on every standard library).
double Uniform(std::mt19937& rng, double lo, double hi) {
  return lo + (hi - lo) * (static_cast<double>(rng()) / 4294967296.0);
}

// Signals p (2-D), constants o2, o3 (2-D): the 2-D tasks of the paper, section IV-A.
Signature PlaneSignature() {
  Signature signature;
  signature.AddSignal("p", 2);
  signature.AddConstant("o2", 2);
  signature.AddConstant("o3", 2);
  return signature;
}

// A scalar signal q for the nested / until formulas.
Signature ScalarSignature() {
  Signature signature;
  signature.AddSignal("q", 1);
  return signature;
}

// `count` smooth curves with `length` samples from (0, 0) to (1, 1): the diagonal plus two
// sine bumps per axis with seeded amplitudes (the bumps vanish at both ends).
std::vector<Trace> PlaneTraces(int length, int count) {
  const Signature signature = PlaneSignature();
  std::mt19937 rng(kSeed);
  std::vector<Trace> traces;
  for (int n = 0; n < count; ++n) {
    Trace trace = MakeZeroTrace(signature, length);
    const double ax = Uniform(rng, -0.2, 0.2), bx = Uniform(rng, -0.1, 0.1);
    const double ay = Uniform(rng, -0.2, 0.2), by = Uniform(rng, -0.1, 0.1);
    for (int t = 0; t < length; ++t) {
      const double s = length > 1 ? static_cast<double>(t) / (length - 1) : 0.0;
      trace.signals[0](t, 0) = s + ax * std::sin(kPi * s) + bx * std::sin(2 * kPi * s);
      trace.signals[0](t, 1) = s + ay * std::sin(kPi * s) + by * std::sin(3 * kPi * s);
    }
    trace.constants[0] << Uniform(rng, 0.3, 0.7), Uniform(rng, 0.3, 0.7);  // o2
    trace.constants[1] << Uniform(rng, 0.6, 0.9), Uniform(rng, 0.1, 0.4);  // o3
    traces.push_back(std::move(trace));
  }
  return traces;
}

// A few seeded oscillations in [0, 1].
std::vector<Trace> ScalarTraces(int length, int count) {
  const Signature signature = ScalarSignature();
  std::mt19937 rng(kSeed + 1);
  std::vector<Trace> traces;
  for (int n = 0; n < count; ++n) {
    Trace trace = MakeZeroTrace(signature, length);
    const double cycles = Uniform(rng, 2.0, 4.0), phase = Uniform(rng, 0.0, 2 * kPi);
    for (int t = 0; t < length; ++t) {
      const double s = length > 1 ? static_cast<double>(t) / (length - 1) : 0.0;
      trace.signals[0](t, 0) = 0.5 + 0.45 * std::sin(2 * kPi * cycles * s + phase);
    }
    traces.push_back(std::move(trace));
  }
  return traces;
}

// Traces are built once per (kind, length) and shared by every benchmark that needs them.
const std::vector<Trace>& CachedTraces(bool plane, int length) {
  static std::map<std::pair<bool, int>, std::vector<Trace>> cache;
  auto it = cache.find({plane, length});
  if (it == cache.end()) {
    constexpr int kMaxBatch = 32;
    it = cache
             .emplace(std::make_pair(plane, length),
                      plane ? PlaneTraces(length, kMaxBatch) : ScalarTraces(length, kMaxBatch))
             .first;
  }
  return it->second;
}

struct Case {
  std::string formula;
  bool plane = true;  // PlaneSignature, else ScalarSignature
  Mode mode = Mode::kLossAndGradient;
  int batch = 1;
  bool complexity = false;  // the length comes from state.range(0)
  int length = 0;           // otherwise fixed here
  // A signed semantics is timed with a margin no trace reaches, so that the hinge is active
  // and every call runs the full reverse pass.
  Semantics semantics = Semantics::kLoss;
};

void Run(benchmark::State& state, const Case& c) {
  const int length = c.complexity ? static_cast<int>(state.range(0)) : c.length;
  std::shared_ptr<const CompiledFormula> compiled;
  try {
    compiled = CompiledFormula::Compile(c.formula, c.plane ? PlaneSignature() : ScalarSignature());
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  const std::vector<Trace>& all = CachedTraces(c.plane, length);
  const std::vector<Trace> traces(all.begin(), all.begin() + c.batch);
  LossOptions options;  // the defaults: gamma 0.005, log-mean-exp
  options.semantics = c.semantics;
  if (c.semantics != Semantics::kLoss) options.margin = 1.0;
  Evaluator evaluator(compiled);
  Trace gradient;
  std::vector<Trace> gradients;

  try {
    // Outside the timed loop: a sanity value, and the first call sizes the buffers.
    state.counters["loss"] = evaluator.Loss(traces[0], options);
    evaluator.LossAndGradient(traces[0], options, 0, &gradient);

    for (auto _ : state) {
      switch (c.mode) {
        case Mode::kLossAndGradient:
          for (const Trace& trace : traces) {
            benchmark::DoNotOptimize(evaluator.LossAndGradient(trace, options, 0, &gradient));
            benchmark::ClobberMemory();
          }
          break;
        case Mode::kLoss:
          for (const Trace& trace : traces) {
            benchmark::DoNotOptimize(evaluator.Loss(trace, options));
          }
          break;
        case Mode::kSatisfied:
          for (const Trace& trace : traces) {
            benchmark::DoNotOptimize(evaluator.Satisfied(trace));
          }
          break;
        case Mode::kLossAndGradientBatch: {
          std::vector<double> losses =
              LossAndGradientBatch(compiled, traces, options, 0, &gradients);
          benchmark::DoNotOptimize(losses.data());
          benchmark::ClobberMemory();
          break;
        }
      }
    }
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }

  const double items = static_cast<double>(c.batch);
  state.SetItemsProcessed(state.iterations() * c.batch);
  state.counters["per_traj"] = benchmark::Counter(
      items, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["per_sample"] = benchmark::Counter(
      items * length, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  if (c.complexity) state.SetComplexityN(length);
}

void Register(const std::string& name, const Case& c) {
  benchmark::RegisterBenchmark(name.c_str(), [c](benchmark::State& state) {
    Run(state, c);
  })->Unit(benchmark::kMicrosecond);
}

void RegisterAll() {
  // The paper's specifications (docs/specs.md), in our syntax.
  const std::vector<std::pair<std::string, std::string>> specs = {
      {"avoid", "G(norm(p - o2)^2 >= 0.1)"},
      {"patrol", "F(p == o2) & F(p == o3)"},
      {"steady", "G(p[1] >= 0.25 & p[1] <= 0.75)"},
      {"slow", "G(norm(d(p)) <= 0.015)"},
  };
  for (Mode mode : {Mode::kLossAndGradient, Mode::kLoss, Mode::kSatisfied}) {
    for (const auto& [spec, formula] : specs) {
      for (int length : {100, 10000}) {
        for (int batch : {1, 32}) {
          Case c;
          c.formula = formula;
          c.mode = mode;
          c.batch = batch;
          c.length = length;
          Register(std::string(ModeName(mode)) + "/" + spec + "/T:" + std::to_string(length) +
                       "/batch:" + std::to_string(batch),
                   c);
        }
      }
    }
  }
  // The batch convenience function (one Evaluator per call) against the loop above.
  for (const auto& [spec, formula] : specs) {
    for (int length : {100, 10000}) {
      Case c;
      c.formula = formula;
      c.mode = Mode::kLossAndGradientBatch;
      c.batch = 32;
      c.length = length;
      Register(
          std::string(ModeName(c.mode)) + "/" + spec + "/T:" + std::to_string(length) + "/batch:32",
          c);
    }
  }
  // Every semantics on every spec at the paper's length: the cost of a signed semantics
  // against today's loss.
  for (const auto& [spec, formula] : specs) {
    for (const auto& [semantics_name, semantics] : kSemanticsNames) {
      for (Mode mode : {Mode::kLossAndGradient, Mode::kLoss}) {
        Case c;
        c.formula = formula;
        c.mode = mode;
        c.length = 100;
        c.semantics = semantics;
        Register("Semantics/" + std::string(semantics_name) + "/" + ModeName(mode) + "/" + spec +
                     "/T:100",
                 c);
      }
    }
  }
  // Linear cost in T: a nested formula and a top-level strong until.
  const std::vector<std::pair<std::string, std::string>> scalar_formulas = {
      {"nested", "G(q >= 0 -> F(q <= 0.5))"},
      {"until", "(q <= 0.3) U (q >= 0.9)"},
  };
  for (const auto& [label, formula] : scalar_formulas) {
    for (Mode mode : {Mode::kLossAndGradient, Mode::kLoss, Mode::kSatisfied}) {
      Case c;
      c.formula = formula;
      c.plane = false;
      c.mode = mode;
      c.complexity = true;
      const std::string name = std::string(ModeName(mode)) + "/" + label;
      benchmark::RegisterBenchmark(name.c_str(), [c](benchmark::State& state) { Run(state, c); })
          ->Unit(benchmark::kMicrosecond)
          ->ArgName("T")
          ->Arg(100)
          ->Arg(1000)
          ->Arg(10000)
          ->Complexity(benchmark::oN);
    }
  }
}

}  // namespace
}  // namespace ltldmp::learn::ltl

int main(int argc, char** argv) {
  ltldmp::learn::ltl::RegisterAll();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
