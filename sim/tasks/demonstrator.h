#pragma once
// A scripted demonstrator that moves like a teleoperator recorded at 20 Hz: a few waypoints,
// minimum-jerk blending between them (the hand stops briefly at each), smooth hand tremor
// (low-pass filtered noise, millimetres) and timing noise, all from one seed. Pour: the cup
// goes towards the container and is TIPPED EARLY, before it is over the container (the
// paper's failure case: balls spill), ending at the pouring roll over the container
// (PourStyle::kCareful tips only once over the container). Reach: straight from the start at
// the table edge to the red cube, passing the purple bowl and ignoring the green cube.

#include <cstdint>

#include "base/input_error.h"
#include "base/name_table.h"
#include "sim/robot/execute.h"
#include "sim/tasks/scene_spec.h"

namespace ltldmp::sim {

enum class PourStyle { kTipEarly, kCareful };
/// The names of PourStyle in files, on the command line and in Python.
inline constexpr base::Named<PourStyle> kPourStyleNames[] = {{"tip_early", PourStyle::kTipEarly},
                                                             {"careful", PourStyle::kCareful}};

struct DemonstratorOptions {
  PourStyle pour_style = PourStyle::kTipEarly;
  /// RMS of the positional tremor per axis (m, >= 0) and of the angular tremor (rad, >= 0).
  double tremor_position_m = 0.0015;
  double tremor_angle_rad = 0.01;
  /// Corner frequency of the tremor's low-pass filter (Hz, > 0, below the 10 Hz Nyquist rate).
  double tremor_cutoff_hz = 1.5;
  /// Each inner waypoint time moves by up to this fraction of its neighbouring segments
  /// (uniform, [0, 0.4]).
  double timing_jitter = 0.1;
  /// Pour: height of the cup bottom above the container rim while pouring (m, > 0).
  double pour_clearance_m = 0.06;

  /// Throws base::InputError naming the bad field.
  void Validate() const;
};

/// A demonstration with spec.episode_samples samples over spec.episode_duration_s, tool poses
/// in the torso frame. The first pose is exactly layout.left_start (the tremor fades in).
/// Deterministic in (spec, layout, seed, options). Throws base::InputError for bad
/// options or spec.
PoseTrajectory ScriptedDemonstration(const SceneSpec& spec, const SceneLayout& layout,
                                     std::uint64_t seed, const DemonstratorOptions& options = {});

/// The minimum-jerk blend 10 s^3 - 15 s^4 + 6 s^5 for s in [0, 1] (clamped outside).
double MinimumJerk(double s);

}  // namespace ltldmp::sim
