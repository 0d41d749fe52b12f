"""The MuJoCo pour and reach scenes of ltldmp (sim/, render/), from Python.

Whole episodes, exactly as the command line runs them:

    import ltldmp.sim as sim
    demo = sim.demonstration("scenes/pour.yaml", seed=3)          # (T, 6), as `ltldmp demo`
    r = sim.run_episode("scenes/pour.yaml", demo, seed=3)          # as `ltldmp sim --json`
    r["balls_spilled"], r["executed"], r["tracking_error_m"]
    sim.render_episode("scenes/pour.yaml", demo, seed=3, video="pour.mp4")

A closed-loop environment in the Gymnasium style (without depending on gymnasium):

    env = sim.PourEnv(seed=3)
    obs, info = env.reset(seed=3)
    obs, reward, terminated, truncated, info = env.step(tool_pose_target)
    info["balls_spilled"], info["balls_in_container"]
    image = env.render()                                           # (H, W, 3) uint8

Poses are 6-D tool poses of the left tool frame in the PR-2's torso frame: x, y, z in metres,
roll, pitch, yaw in radians, R = Rz(yaw) Ry(pitch) Rx(roll) (sim/tasks/scene_spec.h). Arrays are
float64; bad shapes, NaN, unknown carriers and bad scene files raise ValueError with a message.
Scene paths are read relative to the current folder; a relative path that does not exist there
is looked up in ltldmp's data folder, data_dir() (so "scenes/pour.yaml" works anywhere, with the
package installed or in the build tree).
"""

import os
import pathlib

import numpy as np

from ._ltldmp import sim as _sim

__all__ = ["run_episode", "render_episode", "demonstration", "scene_info",
           "read_trajectory_csv", "write_trajectory_csv", "data_dir", "PourEnv", "ReachEnv"]


def data_dir():
    """ltldmp's data folder, holding scenes/ (the scene files) and models/ (the PR-2), as a
    pathlib.Path: $LTLDMP_DATA_DIR when set, else share/ltldmp of the install prefix (or of the
    build tree) this package sits in. ValueError naming the places looked in if there is none."""
    return pathlib.Path(_sim.data_dir())


def _scene_path(scene):
    path = pathlib.Path(os.fspath(scene))
    if path.exists() or path.is_absolute():
        return str(path)
    try:
        installed = data_dir() / path
    except ValueError:
        return str(path)  # reading it then fails with the path as the user gave it
    return str(installed) if installed.exists() else str(path)


def scene_info(scene="scenes/pour.yaml"):
    """The scene file's task ("pour" or "reach"), episode_duration_s, episode_samples,
    timestep_s (and, for pour, ball_count) as a dict."""
    return dict(_sim._scene_summary(_scene_path(scene)))


def demonstration(scene="scenes/pour.yaml", seed=0, style="tip_early"):
    """The scripted demonstration of `ltldmp demo`: a (T, 6) float64 array of tool poses over
    the scene's episode_duration_s (T = episode_samples, 20 Hz).

    Deterministic in (scene, seed, style). Pour: style "tip_early" tips the cup before it is
    over the container (balls spill, the paper's failure case), "careful" tips only over it.
    Reach: straight from the start to the red cube, through the bowl (style ignored).
    """
    poses, _ = _sim._demonstration(_scene_path(scene), int(seed), style)
    return poses


def read_trajectory_csv(path):
    """Reads a trajectory CSV (header t,x,y,z,roll,pitch,yaw): (poses (T, 6), duration_s)."""
    return _sim._read_trajectory_csv(os.fspath(path))


def write_trajectory_csv(path, poses, duration_s):
    """Writes (T, 6) poses over duration_s as the trajectory CSV that `ltldmp sim` reads
    (each number the shortest text that reads back as the same double, whatever the locale)."""
    _sim._write_trajectory_csv(os.fspath(path), poses, float(duration_s))


def _episode(scene, trajectory, duration_s, seed, carrier, controller, hold_s, video, camera,
             execution):
    scene = _scene_path(scene)
    if trajectory is None:
        trajectory = demonstration(scene, seed)
    if isinstance(trajectory, (str, os.PathLike)):
        if duration_s is not None:
            raise ValueError("duration_s: a trajectory CSV carries its own duration (its last t); "
                             "leave duration_s out")
        poses, csv_path, duration = None, os.fspath(trajectory), float("nan")
    else:
        poses, csv_path = trajectory, ""
        duration = scene_info(scene)["episode_duration_s"] if duration_s is None else duration_s
        try:
            duration = float(duration)
        except (TypeError, ValueError):
            raise ValueError(f"duration_s: expected a number of seconds, got {duration_s!r}")
    return _sim._run_episode(scene, poses, csv_path, duration, int(seed), carrier, controller,
                             float(hold_s), video, camera, execution)


def run_episode(scene="scenes/pour.yaml", trajectory=None, duration_s=None, seed=0,
                carrier="pr2", controller="joint_trajectory", hold_s=1.0, execution="retimed"):
    """Runs one episode as `ltldmp sim --json` does and returns its dict.

    scene       scene YAML (scenes/pour.yaml, scenes/reach.yaml)
    trajectory  (T, 6) tool poses (T >= 2, torso frame), or the path of a trajectory CSV, or
                None for the scene's scripted demonstration of `seed`
    duration_s  time from the first to the last sample (s); default the scene's
                episode_duration_s (a CSV has its own: leave it out)
    seed        the scene layout's seed (container / object placement, start pose jitter)
    carrier     "pr2" (the left arm through IK and its joint trajectory controller) or
                "floating_hands" (a mocap hand that follows the trajectory exactly)
    controller  "joint_trajectory" or "position_servo" (PR-2)
    hold_s      time the last pose is held before the metrics (s), as `--hold`
    execution   "retimed" (the path re-timed within the arm's velocity and torque limits,
                never faster than planned; floating hands run the same timing) or
                "as_planned" (the plan's own timing), as `--execution`

    Returns the keys of `ltldmp sim --json` with the same values (docs/episode_metrics.md
    lists them with units: task, seed, carrier, samples, duration_s; pour: balls_total,
    balls_in_container, balls_spilled, balls_in_cup; reach: final_target_distance_m,
    reached_target, min_bowl_distance_m, bowl_clearance_m, min_green_distance_m,
    visited_green; start_offset_m, max_tracking_error_m, saturated_steps, peak_effort_ratio,
    planned_duration_s, executed_duration_s, completed, stop_reason, issues, sim_seconds,
    wall_seconds, realtime_factor) plus executed (K + 1, 6),
    the executed tool poses at the plan's sample period of executed time (K + 1 = T as
    planned, more when the retimed motion is slower), and tracking_error_m (K + 1,). Counts and the seed are int, times and distances float (None where
    not finite, as the JSON's null); the dict is built from the C++ result, so no locale can
    change a number. Only wall_seconds and realtime_factor depend on the clock.
    """
    return _episode(scene, trajectory, duration_s, seed, carrier, controller, hold_s, "",
                    "overview", execution)


def render_episode(scene="scenes/pour.yaml", trajectory=None, duration_s=None, seed=0,
                   carrier="pr2", controller="joint_trajectory", hold_s=1.0, *, video,
                   camera="overview", execution="retimed"):
    """run_episode that also writes an MP4 (H.264, 640x480, 30 fps) of the episode to `video`,
    as `ltldmp sim --video`: the planned (blue) and executed (orange) tool paths, the
    constraint regions and the running counts. camera: "overview" (or "head_camera" with the
    PR-2, or "free"). The metrics are bit-identical to run_episode's."""
    video = os.fspath(video)
    if not video.endswith(".mp4"):
        raise ValueError(f"video: expected a file name ending in .mp4, got {video!r}")
    return _episode(scene, trajectory, duration_s, seed, carrier, controller, hold_s, video,
                    camera, execution)


class _SceneEnv:
    """What PourEnv and ReachEnv share; see their docstrings."""

    _task = None

    def __init__(self, scene, seed=0, carrier="pr2", max_steps=None, control_period_s=None,
                 settle_s=0.2, render_size=(480, 640), camera="overview"):
        scene = _scene_path(scene)
        task = scene_info(scene)["task"]
        if task != self._task:
            raise ValueError(f"scene: {type(self).__name__} needs a {self._task} scene, "
                             f"{scene} is a {task} scene")
        self._episode = _sim._Episode(scene, int(seed), carrier,
                                      0.0 if control_period_s is None else float(control_period_s),
                                      float(settle_s))
        if max_steps is None:
            period = self._episode.control_period_s
            # The scene's trajectory length plus the 1 s hold of run_episode.
            max_steps = (self._episode.episode_samples - 1) + int(round(1.0 / period))
        if int(max_steps) < 1:
            raise ValueError(f"max_steps: expected an integer >= 1, got {max_steps!r}")
        self.max_steps = int(max_steps)
        height, width = render_size
        self.render_size = (int(height), int(width))
        self.camera = camera
        self._layout = self._episode.layout()
        self._previous_tool = None

    # --- what the environment is ------------------------------------------------------------
    @property
    def control_period_s(self):
        """Simulated time of one step (s): the scene's sample period (0.05 s) unless given."""
        return self._episode.control_period_s

    @property
    def seed(self):
        """The seed of the current scene layout."""
        return self._episode.seed

    @property
    def carrier(self):
        return self._episode.carrier

    @property
    def layout(self):
        """The current layout: "start" (the tool's start pose) and the task's objects (torso
        frame), plus the sizes the reward uses."""
        return {key: np.copy(value) for key, value in self._layout.items()}

    @property
    def start_pose(self):
        """The tool's start pose (6,) of the current layout: where reset() puts it."""
        return np.copy(self._layout["start"])

    action_shape = (6,)

    # --- the Gymnasium-style calls ----------------------------------------------------------
    def reset(self, seed=None, options=None):
        """Starts an episode: returns (obs, info). seed: a new layout seed (the scene is
        rebuilt, deterministically); None keeps the current one. options is ignored.

        A reset that fails (RuntimeError, e.g. the PR-2 cannot reach that seed's start pose)
        changes nothing: the environment keeps its seed, layout and episode, which step() goes
        on with, and the message says which seed it kept."""
        self._episode.reset(None if seed is None else int(seed))
        self._layout = self._episode.layout()
        self._previous_tool = self._episode.tool_pose()
        metrics = self._episode.metrics()
        obs = self._observation(self._previous_tool, self._previous_tool, metrics)
        self._reward_state = self._reward_base(obs, metrics)
        return obs, self._info(metrics, None)

    def step(self, action):
        """Moves the tool towards the pose `action` (6,) over one control period and returns
        (obs, reward, terminated, truncated, info)."""
        if self._previous_tool is None:
            raise RuntimeError("step() before reset(): call reset() first")
        outcome = self._episode.step(action)
        tool = self._episode.tool_pose()
        metrics = self._episode.metrics()
        obs = self._observation(tool, self._previous_tool, metrics)
        self._previous_tool = tool
        reward, self._reward_state = self._reward(obs, metrics, self._reward_state)
        terminated = not outcome["ok"]
        truncated = (not terminated) and self._episode.steps >= self.max_steps
        return obs, reward, terminated, truncated, self._info(metrics, outcome)

    def render(self):
        """The current state from `camera` as a (H, W, 3) uint8 RGB array (off-screen OSMesa
        rendering; H, W = render_size, at most 480 x 640)."""
        height, width = self.render_size
        return self._episode.render(self.camera, width, height)

    def close(self):
        pass

    # --- parts ------------------------------------------------------------------------------
    def _info(self, metrics, outcome):
        info = dict(metrics)
        info["time_s"] = self._episode.time_s
        info["steps"] = self._episode.steps
        if outcome is not None:
            info["tracking_error_m"] = outcome["tracking_error_m"]
            info["saturated_steps"] = outcome["saturated_steps"]
            info["issues"] = outcome["issues"]
            info["stop_reason"] = outcome["stop_reason"]
        return info

    def _velocity(self, tool, previous):
        return (tool[:3] - previous[:3]) / self.control_period_s


class PourEnv(_SceneEnv):
    """The pour task as a closed-loop environment (Gymnasium's reset/step/render, no gymnasium).

        env = ltldmp.sim.PourEnv(scene="scenes/pour.yaml", seed=0, carrier="pr2")
        obs, info = env.reset(seed=3)
        obs, reward, terminated, truncated, info = env.step(tool_pose_target)

    Parameters: scene (a pour scene YAML), seed (the layout: container and start pose
    jitter), carrier ("pr2" or "floating_hands"), max_steps (truncation), control_period_s
    (None: the scene's sample period), settle_s (PR-2: time the start pose is held after each
    reset, as run_episode's executor), render_size ((H, W), at most (480, 640)), camera.
    A reset settles the balls in the cup first (about 0.5 s of wall time); a step of the pour
    costs about 30 ms (1.5x faster than real time on this 2-core machine).

    Action: the tool pose target (6,) float64, x y z (m) roll pitch yaw (rad) of the left tool
    (the cup's holder) in the torso frame. Each step lasts one control period, by default the
    scene's sample period (episode_duration_s / (episode_samples - 1) = 0.05 s, 20 Hz, 25
    physics steps of 2 ms). With the PR-2 the target is solved by IK (warm-started at the last
    target) and the joints follow a cubic Hermite segment from the current setpoint to it (the
    same joint trajectory controller, feed-forward and gains as run_episode); with floating
    hands the hand follows that segment in pose space. A scripted trajectory sent sample by
    sample is followed closely but not bit-identically to run_episode, whose spline looks ahead
    over the whole plan.

    Observation (15,) float64:
        [0:6]    tool pose now (x y z, roll pitch yaw wrapped to (-pi, pi]), torso frame
        [6:9]    tool velocity (m/s), the mean over the last step (0 after reset)
        [9:12]   container frame origin (centre of its bottom), torso frame
        [12:15]  fractions of the balls in the cup, in the container, spilled

    Reward: the change of (balls_in_container - balls_spilled) in the step, so an episode's
    return is balls_in_container - balls_spilled at its end. A ball in the air counts as
    spilled until it lands; leave some steps at the end (holding the pose) for them to land.
    terminated: the simulation stopped (a MuJoCo warning; info["stop_reason"] says why); step()
    then raises until reset(). truncated: max_steps steps were taken (default: the scene's 99
    samples plus 1 s of hold, 119 steps).

    info: balls_total, balls_in_container, balls_spilled, balls_in_cup, time_s, steps, and
    after a step tracking_error_m (distance of the tool from the target at the step's end),
    saturated_steps, issues [{"sample": step, "what": text}, ...] (the shape of every issue
    list in ltldmp), stop_reason.

    render() -> (H, W, 3) uint8 from the off-screen renderer (camera "overview"; with the PR-2
    also "head_camera"; render_size=(480, 640) at most). Determinism: the same seed and actions
    give bit-identical observations; reset(seed) rebuilds the layout of that seed.
    """

    _task = "pour"
    observation_shape = (15,)

    def __init__(self, scene="scenes/pour.yaml", seed=0, carrier="pr2", max_steps=None,
                 control_period_s=None, settle_s=0.2, render_size=(480, 640),
                 camera="overview"):
        super().__init__(scene, seed, carrier, max_steps, control_period_s, settle_s,
                         render_size, camera)

    def _observation(self, tool, previous, metrics):
        total = float(metrics["balls_total"])
        return np.concatenate([
            tool, self._velocity(tool, previous), self._layout["container"],
            [metrics["balls_in_cup"] / total, metrics["balls_in_container"] / total,
             metrics["balls_spilled"] / total]])

    def _reward_base(self, obs, metrics):
        return metrics["balls_in_container"] - metrics["balls_spilled"]

    def _reward(self, obs, metrics, before):
        now = self._reward_base(obs, metrics)
        return float(now - before), now


class ReachEnv(_SceneEnv):
    """The reach task as a closed-loop environment (Gymnasium's reset/step/render, no gymnasium).

        env = ltldmp.sim.ReachEnv(scene="scenes/reach.yaml", seed=0, carrier="pr2")
        obs, info = env.reset(seed=3)
        obs, reward, terminated, truncated, info = env.step(tool_pose_target)

    Parameters, action and control period as PourEnv: a tool pose target (6,) in the torso
    frame, reached over one control period (0.05 s by default). A reset takes milliseconds, a
    step about 1 ms with the PR-2 and 0.1 ms with floating hands.

    Observation (18,) float64:
        [0:6]    tool pose now (x y z, roll pitch yaw wrapped to (-pi, pi]), torso frame
        [6:9]    tool velocity (m/s), the mean over the last step (0 after reset)
        [9:12]   red cube centre (the target), torso frame
        [12:15]  purple bowl centre (to avoid)
        [15:18]  green cube centre (to visit)

    Reward per step: -(distance of the tool to the red cube, m) - 1 if the tool is inside the
    bowl's radius (bowl_radius_m of the layout) of its centre. terminated / truncated as
    PourEnv (default max_steps 119).

    info: the reach metrics of the path so far, as run_episode's (final_target_distance_m is
    the distance now, reached_target, min_bowl_distance_m, bowl_clearance_m,
    min_green_distance_m, visited_green), time_s, steps, and after a step tracking_error_m,
    saturated_steps, issues, stop_reason. render() and determinism as PourEnv.
    """

    _task = "reach"
    observation_shape = (18,)

    def __init__(self, scene="scenes/reach.yaml", seed=0, carrier="pr2", max_steps=None,
                 control_period_s=None, settle_s=0.2, render_size=(480, 640),
                 camera="overview"):
        super().__init__(scene, seed, carrier, max_steps, control_period_s, settle_s,
                         render_size, camera)

    def _observation(self, tool, previous, metrics):
        layout = self._layout
        return np.concatenate([tool, self._velocity(tool, previous), layout["red_cube"],
                               layout["bowl"], layout["green_cube"]])

    def _reward_base(self, obs, metrics):
        return None

    def _reward(self, obs, metrics, before):
        tool = obs[0:3]
        layout = self._layout
        reward = -float(np.linalg.norm(tool - layout["red_cube"]))
        if np.linalg.norm(tool - layout["bowl"]) < layout["bowl_radius_m"]:
            reward -= 1.0
        return reward, None
