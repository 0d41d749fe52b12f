#pragma once
// Shared helpers of the learn/train tests: the 2-D scene layout and examples from the 2-D
// task generators (exception messages: tests/support/error_message.h).

#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "learn/demos/scene.h"
#include "learn/demos/tasks.h"
#include "learn/train/input_layout.h"
#include "learn/train/trainer.h"

namespace ltldmp::learn::train::test_support {

// The 2-D scene layout: start, goal, o1, o2, o3, two values each (the same as
// experiments/two_d's TwoDLayout(), which a learn-only build does not have).
inline InputLayout TwoDLayout() {
  std::vector<InputSlice> slices;
  for (size_t i = 0; i < demos::kSceneConstantNames.size(); ++i) {
    slices.push_back({std::string(demos::kSceneConstantNames[i]), static_cast<int>(2 * i), 2});
  }
  return InputLayout(std::move(slices), "start", "goal");
}

inline std::string Spec(demos::Task task) { return std::string(demos::SpecText(task)); }

// `count` examples of `task` with `samples` points from a generator seeded with `seed`.
inline std::vector<Example> MakeExamples(demos::Task task, int count, int samples,
                                         std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<Example> examples;
  for (const demos::Demonstration& demo : demos::GenerateDemonstrations(task, count, samples, rng)) {
    examples.push_back({demo.scene.Inputs(), demo.trajectory});
  }
  return examples;
}

}  // namespace ltldmp::learn::train::test_support
