"""The MuJoCo pour and reach scenes of ltldmp (sim/, render/), from Python.

Whole episodes, exactly as the command line runs them:

    import ltldmp.sim as sim
    demo = sim.demonstration("scenes/pour.yaml", seed=3)          # (T, 6), as `ltldmp demo`
    r = sim.run_episode("scenes/pour.yaml", demo, seed=3)          # as `ltldmp sim --json`
    r["balls_spilled"], r["executed"], r["tracking_error_m"]
    sim.render_episode("scenes/pour.yaml", demo, seed=3, video="pour.mp4")

Closed-loop environments with Gymnasium's interface (gymnasium.Env subclasses when gymnasium is
importable; it is not needed), and check_env, Gymnasium's checker rules:

    with sim.PourEnv(seed=3, render_mode="rgb_array") as env:
        obs, info = env.reset(seed=3)                              # the layout of seed 3
        obs, reward, terminated, truncated, info = env.step(tool_pose_target)
        info["balls_spilled"], info["balls_in_container"]
        image = env.render()                                       # (H, W, 3) uint8
        env.reset()                                                # the next layout

Episodes as robomimic HDF5 datasets (docs/hdf5.md; ltldmp.hdf5's docstring):

    env = sim.RecordEpisode(sim.ReachEnv(carrier="floating_hands"))
    ...reset and step it...
    sim.export_hdf5("reach.hdf5", env)                            # data/demo_i/{obs, actions, ...}
    sim.load_hdf5("reach.hdf5"), sim.load_demonstrations("reach.hdf5", "scenes/reach.yaml")

Poses are 6-D tool poses of the left tool frame in the PR-2's torso frame: x, y, z in metres,
roll, pitch, yaw in radians, R = Rz(yaw) Ry(pitch) Rx(roll) (sim/tasks/scene_spec.h). Arrays are
float64 (the environments' actions may be of any float or integer dtype, arrays or tensors);
bad shapes, NaN, unknown carriers and bad scene files raise ValueError with a message.
Scene paths are read relative to the current folder; a relative path that does not exist there
is looked up in ltldmp's data folder, data_dir() (so "scenes/pour.yaml" works anywhere, with the
package installed or in the build tree).
"""

import copy
import functools
import os
import pathlib

import numpy as np

from ._ltldmp import sim as _sim
from .env_checker import check_env
from .spaces import Box, Closing, EnvBase

__all__ = ["run_episode", "render_episode", "demonstration", "scene_info",
           "read_trajectory_csv", "write_trajectory_csv", "data_dir", "PourEnv", "ReachEnv",
           "check_env", "check_seed", "make_vec", "WORKSPACE_LOW", "WORKSPACE_HIGH",
           "RecordEpisode", "export_hdf5", "load_hdf5", "load_demonstrations"]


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


# --- the environments -----------------------------------------------------------------------

# The left arm's reach, from the PR-2's URDF (models/pr2; sim/robot/pr2_mjcf.h builds the same
# chain): the shoulder pan joint sits at (0, 0.188, 0) in the torso frame, the shoulder lift
# joint 0.1 m out from it, the elbow 0.4 m further (upper arm), the wrist 0.321 m beyond the
# elbow (forearm) and the gripper tool frame 0.18 m beyond the wrist. So no tool position is
# farther than 0.1 + 0.4 + 0.321 + 0.18 = 1.001 m from the shoulder pan joint's origin, and the
# box around that ball holds every position the arm can reach (not every position in it is
# reachable: the IK then fails, see terminate_on_failure).
_LEFT_SHOULDER = np.array([0.0, 0.188, 0.0])
_ARM_REACH_M = 0.1 + 0.4 + 0.321 + 0.18
# Angles: one turn either way, so any orientation and any unwrapped (continuous) angle path
# within a turn of zero are inside the box.
_ANGLE_BOUND = 2 * np.pi
WORKSPACE_LOW = np.concatenate([_LEFT_SHOULDER - _ARM_REACH_M, [-_ANGLE_BOUND] * 3])
WORKSPACE_HIGH = np.concatenate([_LEFT_SHOULDER + _ARM_REACH_M, [_ANGLE_BOUND] * 3])

_ACTION_MODES = ("absolute", "relative")
_OUT_OF_BOUNDS = ("clip", "raise")
_RENDER_MODES = ("rgb_array",)
_SEED_LIMIT = 2 ** 64


def check_seed(seed, name="seed"):
    """`seed` as a Python int if it is an integer in [0, 2**64) (int or numpy integer, not
    bool); ValueError saying what was got otherwise. Nothing is truncated or converted: 3.7,
    "3", True and 2**64 are all refused."""
    if isinstance(seed, (bool, np.bool_)) or not isinstance(seed, (int, np.integer)):
        raise ValueError(f"{name}: expected an integer in [0, 2**64), got {seed!r} "
                         f"({type(seed).__name__})")
    seed = int(seed)
    if not 0 <= seed < _SEED_LIMIT:
        raise ValueError(f"{name}: expected an integer in [0, 2**64), got {seed}")
    return seed


def _as_pose(action, name="action"):
    """A (6,) float64 copy of a pose given as a numpy array, a sequence or a (CPU or GPU) torch
    tensor of floats or integers of any width."""
    if hasattr(action, "detach") and hasattr(action, "cpu"):  # a torch tensor, without torch
        action = action.detach().cpu().numpy()
    try:
        array = np.asarray(action)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: expected 6 numbers, got {action!r}"[:200]) from None
    if array.dtype.kind not in "fiu":
        raise ValueError(f"{name}: expected numbers (a float or integer dtype), got dtype "
                         f"{array.dtype} ({action!r})"[:200])
    if array.shape != (6,):
        raise ValueError(f"{name}: expected a tool pose of shape (6,) (x, y, z in m, roll, "
                         f"pitch, yaw in rad, torso frame), got {array.shape}")
    array = array.astype(np.float64)
    bad = np.flatnonzero(~np.isfinite(array))
    if bad.size:
        value = "NaN" if np.isnan(array[bad[0]]) else "Inf"  # as the compiled checks say it
        raise ValueError(f"{name}: expected finite values, got {value} at index ({bad[0]},)")
    return array


class _SceneEnv(Closing, EnvBase):
    """What PourEnv and ReachEnv share; see their docstrings."""

    _task = None
    metadata = {"render_modes": list(_RENDER_MODES), "render_fps": 20}
    spec = None  # gymnasium.make sets it; None when the class is constructed directly

    def __init__(self, scene, seed, carrier, max_steps, control_period_s, settle_s, render_size,
                 camera, render_mode, action_mode, out_of_bounds, max_delta_m, max_delta_rad,
                 terminate_on_failure):
        self._episode = None  # close() works even if the constructor raises below
        # What pickling rebuilds the environment from (__getstate__).
        self._arguments = dict(
            scene=os.path.abspath(_scene_path(scene)), seed=seed, carrier=carrier,
            max_steps=max_steps,
            control_period_s=control_period_s, settle_s=settle_s, render_size=render_size,
            camera=camera, render_mode=render_mode, action_mode=action_mode,
            out_of_bounds=out_of_bounds, max_delta_m=max_delta_m, max_delta_rad=max_delta_rad,
            terminate_on_failure=terminate_on_failure)
        scene = _scene_path(scene)
        task = scene_info(scene)["task"]
        if task != self._task:
            raise ValueError(f"scene: {type(self).__name__} needs a {self._task} scene, "
                             f"{scene} is a {task} scene")
        seed = check_seed(seed)
        if render_mode is not None and render_mode not in _RENDER_MODES:
            raise ValueError(f"render_mode: expected 'rgb_array' or None, got {render_mode!r}")
        if action_mode not in _ACTION_MODES:
            raise ValueError(f"action_mode: expected 'absolute' or 'relative', got "
                             f"{action_mode!r}")
        if out_of_bounds not in _OUT_OF_BOUNDS:
            raise ValueError(f"out_of_bounds: expected 'clip' or 'raise', got "
                             f"{out_of_bounds!r}")
        for name, value in (("max_delta_m", max_delta_m), ("max_delta_rad", max_delta_rad)):
            if not (isinstance(value, (int, float)) and np.isfinite(value) and value > 0):
                raise ValueError(f"{name}: expected a number > 0, got {value!r}")
        if control_period_s is not None and not isinstance(control_period_s, (int, float)):
            raise ValueError(f"control_period_s: expected a time in s, got {control_period_s!r}")
        self._episode = _sim._Episode(scene, seed, carrier,
                                      0.0 if control_period_s is None else float(control_period_s),
                                      float(settle_s))
        if max_steps is None:
            # The scene's trajectory length plus the 1 s hold of run_episode.
            max_steps = (self._episode.episode_samples - 1) + int(round(1.0 / self.control_period_s))
        if isinstance(max_steps, bool) or not isinstance(max_steps, (int, np.integer)) or \
                max_steps < 1:
            raise ValueError(f"max_steps: expected an integer >= 1, got {max_steps!r}")
        self.max_steps = int(max_steps)
        self.render_size = self._checked_render_size(render_size)
        self.camera = camera
        self.render_mode = render_mode
        self.action_mode = action_mode
        self.out_of_bounds = out_of_bounds
        self.terminate_on_failure = bool(terminate_on_failure)
        self.metadata = dict(self.metadata, render_fps=1.0 / self.control_period_s)
        if action_mode == "absolute":
            self.action_space = Box(WORKSPACE_LOW, WORKSPACE_HIGH, dtype=np.float64)
        else:
            bound = np.array([max_delta_m] * 3 + [max_delta_rad] * 3, dtype=np.float64)
            self.action_space = Box(-bound, bound, dtype=np.float64)
        self.observation_space = Box(*self._observation_bounds(), dtype=np.float64)
        self._np_random = np.random.Generator(np.random.PCG64(seed))
        self._pending_seed = seed  # the layout of the first reset() without a seed
        self._layout = self._episode.layout()
        self._previous_tool = None
        self._target = None
        self._over = None  # None before reset(); after a step, why the episode is over or ""

    # --- what the environment is ------------------------------------------------------------
    @property
    def control_period_s(self):
        """Simulated time of one step (s): the scene's sample period (0.05 s) unless given."""
        return self._open().control_period_s

    @property
    def seed(self):
        """The layout seed of the current scene (what `ltldmp sim --seed` takes)."""
        return self._open().seed

    @property
    def carrier(self):
        return self._open().carrier

    @property
    def camera(self):
        """The camera render() uses: one of the scene's cameras ("overview"; with the PR-2
        also "head_camera") or "free". Assigning an unknown name raises ValueError."""
        return self._camera

    @camera.setter
    def camera(self, name):
        names = self._open().camera_names() + ["free"]
        if name not in names:
            raise ValueError(f"camera: unknown camera {name!r}; the scene's cameras are: "
                             f"{', '.join(names)}")
        self._camera = name

    @property
    def layout(self):
        """The current layout: "seed", "start" (the tool's start pose) and the task's objects
        (torso frame, (3,) or (6,) arrays), plus the sizes the reward uses (plain numbers)."""
        return {key: np.copy(value) if isinstance(value, np.ndarray) else value
                for key, value in self._layout.items()}

    @property
    def start_pose(self):
        """The tool's start pose (6,) of the current layout: where reset() puts it."""
        return np.copy(self._layout["start"])

    @property
    def np_random(self):
        """The numpy Generator the layouts of reset() without a seed are drawn from:
        Generator(PCG64(s)) after reset(seed=s) (or from the constructor's seed)."""
        return self._np_random

    @np_random.setter
    def np_random(self, generator):
        self._np_random = generator
        self._pending_seed = None

    @property
    def unwrapped(self):
        return self

    action_shape = (6,)

    # --- the Gymnasium calls ----------------------------------------------------------------
    def reset(self, *, seed=None, options=None):
        """Starts an episode: returns (obs, info).

        seed: None or an integer in [0, 2**64) (anything else: ValueError). reset(seed=s)
        builds the layout of layout seed s itself (the layout `ltldmp sim --seed s` runs) and
        seeds the generator np_random = numpy.random.Generator(numpy.random.PCG64(s)); every
        reset() without a seed then builds the layout of the next layout seed drawn from it,
        np_random.integers(0, 2**64, dtype=numpy.uint64). So the same seed gives the same
        sequence of layouts. Before any seeded reset the constructor's seed plays that part
        (the first reset() builds its layout). info["seed"] is the layout seed used.
        options is ignored.

        A reset that fails (RuntimeError, e.g. the PR-2 cannot reach that seed's start pose)
        changes nothing: the environment keeps its seed, layout, generator and episode, which
        step() goes on with, and the message says which seed it kept."""
        episode = self._open()
        if seed is not None:
            seed = check_seed(seed)
            generator, layout_seed = np.random.Generator(np.random.PCG64(seed)), seed
        elif self._pending_seed is not None:
            generator, layout_seed = self._np_random, self._pending_seed
        else:
            generator = copy.deepcopy(self._np_random)  # advanced only if the reset works
            layout_seed = int(generator.integers(0, _SEED_LIMIT, dtype=np.uint64))
        episode.reset(layout_seed)
        self._np_random, self._pending_seed = generator, None
        self._layout = episode.layout()
        self._previous_tool = episode.tool_pose()
        self._target = np.copy(self._layout["start"])  # what relative actions add to
        self._over = ""
        metrics = self._metrics()
        obs = self._observation(self._previous_tool, self._previous_tool, metrics)
        self._reward_state = self._reward_base(obs, metrics)
        info = self._info(metrics, None)
        info["seed"] = layout_seed
        return obs, info

    def step(self, action):
        """Moves the tool towards the target the action gives over one control period and
        returns (obs, reward, terminated, truncated, info); see the class docstring."""
        episode = self._open()
        if self._over is None:
            raise RuntimeError("step() before reset(): call reset() first")
        if self._over:
            raise RuntimeError(f"step() after the episode ended ({self._over}): call reset() "
                               "first")
        target, clipped = self._target_of(action)
        outcome = episode.step(target)
        self._target = target
        tool = episode.tool_pose()
        metrics = self._metrics()
        obs = self._observation(tool, self._previous_tool, metrics)
        self._previous_tool = tool
        reward, self._reward_state = self._reward(obs, metrics, self._reward_state)
        info = self._info(metrics, outcome)
        info["action_clipped"] = clipped
        reason = self._termination(outcome, info)
        terminated = reason is not None
        truncated = (not terminated) and episode.steps >= self.max_steps
        info["termination_reason"] = reason
        if terminated:
            self._over = f"terminated: {reason}"
        elif truncated:
            self._over = f"truncated after max_steps={self.max_steps} steps"
        return obs, reward, terminated, truncated, info

    def state(self):
        """The simulator state now, as robomimic's datasets store it (`states`): one float64
        vector of MuJoCo's time, qpos, qvel, act, mocap_pos and mocap_quat (state_layout()
        gives the sizes). The PR-2's controller state (its setpoint) is not part of it."""
        return self._open().state()

    def state_layout(self):
        """{"time": 1, "qpos": nq, "qvel": nv, "act": na, "mocap_pos": 3 nmocap, "mocap_quat":
        4 nmocap}: the parts of state(), in order."""
        return dict(self._open().state_layout())

    def render(self):
        """render_mode "rgb_array": the current state from `camera` as a (H, W, 3) uint8 RGB
        array (off-screen OSMesa rendering; H, W = render_size). render_mode None: None (as
        Gymnasium's environments, which render nothing then)."""
        episode = self._open()
        if self.render_mode is None:
            return None
        height, width = self.render_size
        return episode.render(self._camera, width, height)

    def close(self):
        """Releases the scene, the simulation and the renderer. Every call but close() raises
        RuntimeError afterwards; closing again does nothing."""
        self._episode = None

    def __getstate__(self):
        """Pickling (and copy.deepcopy): the constructor's arguments, the current layout seed,
        the camera and np_random, from which __setstate__ rebuilds the environment. The copy
        has the current layout and continues the same sequence of layouts: its reset() (without
        a seed) builds the layout the original's reset() would. The physics state of an episode
        under way is not carried: the copy needs reset() before step(), as a new environment
        does. A closed environment cannot be pickled (RuntimeError)."""
        episode = self._open()
        return {"arguments": dict(self._arguments, seed=episode.seed),
                "camera": self._camera, "np_random": self._np_random,
                "pending_seed": self._pending_seed}

    def __setstate__(self, state):
        _SceneEnv.__init__(self, **state["arguments"])
        self.camera = state["camera"]
        self._np_random = state["np_random"]
        self._pending_seed = state["pending_seed"]

    def __reduce__(self):
        return (_rebuilt, (type(self),), self.__getstate__())

    def __repr__(self):
        state = "closed" if self._episode is None else f"seed {self._episode.seed}"
        return f"<{type(self).__name__} {self._task} scene, {state}>"

    # --- parts ------------------------------------------------------------------------------
    def _open(self):
        if self._episode is None:
            raise RuntimeError(f"{type(self).__name__} is closed: make a new environment")
        return self._episode

    def _checked_render_size(self, render_size):
        width_max, height_max = self._open().offscreen_size
        try:
            height, width = render_size
        except (TypeError, ValueError):
            raise ValueError(f"render_size: expected (height, width), got {render_size!r}") \
                from None
        for value in (height, width):
            if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
                raise ValueError(f"render_size: expected two integers >= 1, got {render_size!r}")
        if height > height_max or width > width_max:
            raise ValueError(f"render_size: ({height}, {width}) is larger than the scene's "
                             f"offscreen buffer ({height_max}, {width_max}) (its <visual><global "
                             f"offheight/offwidth>)")
        return int(height), int(width)

    def _target_of(self, action):
        """The absolute target of `action` and whether it was clipped into the action space
        (out_of_bounds "clip") or ValueError (out_of_bounds "raise")."""
        action = _as_pose(action)
        space = self.action_space
        outside = (action < space.low) | (action > space.high)
        if outside.any():
            if self.out_of_bounds == "raise":
                index = int(np.flatnonzero(outside)[0])
                raise ValueError(
                    f"action: {action[index]} at index ({index},) is outside the action space "
                    f"[{space.low[index]}, {space.high[index]}] ({self.action_mode} actions; "
                    f"out_of_bounds='clip' clips instead)")
            action = np.clip(action, space.low, space.high)
        if self.action_mode == "absolute":
            return action, bool(outside.any())
        target = self._target + action
        beyond = (target < WORKSPACE_LOW) | (target > WORKSPACE_HIGH)
        if beyond.any() and self.out_of_bounds == "raise":
            raise ValueError(f"action: the target {target} leaves the workspace box "
                             f"[{WORKSPACE_LOW}, {WORKSPACE_HIGH}]")
        return np.clip(target, WORKSPACE_LOW, WORKSPACE_HIGH), bool(outside.any() or beyond.any())

    def _termination(self, outcome, info):
        """Why the episode ends after this step, or None."""
        if not outcome["ok"]:
            return outcome["stop_reason"]
        if self.terminate_on_failure:
            if not outcome["ik_converged"]:
                return "IK failure: " + next(
                    (i["what"] for i in outcome["issues"] if not i["what"].startswith("torque")),
                    "the target's IK did not converge")
            if outcome["saturated_steps"] > 0:
                return next(i["what"] for i in outcome["issues"] if i["what"].startswith("torque"))
        return self._task_end(info)

    def _task_end(self, info):
        """Why the task is over after this step (nothing the policy does can change its
        outcome any more), or None."""
        return None

    def _metrics(self):
        return self._episode.metrics()

    def _info(self, metrics, outcome):
        info = dict(metrics)
        info["time_s"] = self._episode.time_s
        info["steps"] = self._episode.steps
        if outcome is not None:
            info["tracking_error_m"] = outcome["tracking_error_m"]
            info["saturated_steps"] = outcome["saturated_steps"]
            info["ik_converged"] = outcome["ik_converged"]
            info["issues"] = outcome["issues"]
            info["stop_reason"] = outcome["stop_reason"]
        return info

    def _velocity(self, tool, previous):
        return (tool[:3] - previous[:3]) / self.control_period_s

    def _observation_bounds(self):
        """(low, high) of the observation: the tool pose's angles are wrapped to [-pi, pi],
        the rest (positions, velocities) unbounded; subclasses add their parts."""
        low = np.full(self.observation_shape, -np.inf)
        low[3:6] = -np.pi
        return low, -low


_ENV_PARAMETERS = """Parameters (all checked here; a bad one raises ValueError naming it):
        scene                 the scene YAML
        seed                  the layout seed of the first reset() without a seed and of
                              np_random until a reset(seed=...), an integer in [0, 2**64)
        carrier               "pr2" (the left arm through IK) or "floating_hands"
        max_steps             steps after which an episode is truncated (integer >= 1; None:
                              the scene's episode_samples - 1 plus 1 s of hold, 119)
        control_period_s      simulated time of one step, a whole multiple of the scene's
                              physics step (timestep_s, 2 ms); None: the scene's sample period
                              rounded to physics steps (0.05 s, 20 Hz)
        settle_s              PR-2: time the start pose is held after each reset (s >= 0)
        render_size           (height, width) of render()'s images, at most the scene's
                              offscreen buffer (480, 640)
        camera                render()'s camera: "overview", "head_camera" (PR-2) or "free"
        render_mode           "rgb_array" (render() returns images) or None (it returns None)
        action_mode           "absolute": the action is the tool pose target (6,) in the torso
                              frame, inside WORKSPACE_LOW..WORKSPACE_HIGH; "relative": the action
                              is a change of the target per step, at most max_delta_m (x, y, z)
                              and max_delta_rad (roll, pitch, yaw) per coordinate, added to the
                              last target (the start pose after reset) and kept in the workspace
        out_of_bounds         an action outside action_space is "clip"ped into it
                              (info["action_clipped"] says so) or "raise"s ValueError (nothing
                              changes)
        max_delta_m, max_delta_rad   the relative action's bounds per step (> 0)
        terminate_on_failure  end the episode when the PR-2's IK of the target fails or a motor
                              hits its torque limit in the step (info["termination_reason"] says
                              which); False: such steps are only listed in info["issues"]"""


def _rebuilt(env_class):
    """An uninitialised env_class, which __setstate__ then builds (pickling)."""
    return env_class.__new__(env_class)


class PourEnv(_SceneEnv):
    __doc__ = """The pour task as a closed-loop environment with Gymnasium's interface (a
    gymnasium.Env when gymnasium is importable; it is not needed).

        with ltldmp.sim.PourEnv(seed=3) as env:
            obs, info = env.reset(seed=3)           # the layout of `ltldmp sim --seed 3`
            obs, reward, terminated, truncated, info = env.step(env.action_space.sample())

    """ + _ENV_PARAMETERS + """

    A reset settles the balls in the cup first (about 0.5 s of wall time); a step of the pour
    costs about 30 ms (1.5x faster than real time on this 2-core machine).

    Action (action_space, Box float64; float32, float64 and integer arrays or tensors are
    accepted alike): the tool pose target, x y z (m) roll pitch yaw (rad) of the left tool (the
    cup's holder) in the torso frame, R = Rz(yaw) Ry(pitch) Rx(roll). action_mode "absolute":
    the box WORKSPACE_LOW..WORKSPACE_HIGH, positions within 1.001 m of the left shoulder (the
    arm's full reach, from the PR-2's link lengths: every reachable position is inside, not
    every position inside is reachable), angles in [-2 pi, 2 pi]. Each step lasts one control
    period. With the PR-2 the target is solved by IK (warm-started at the last target) and the
    joints follow a cubic Hermite segment from the current setpoint to it (the same joint
    trajectory controller, feed-forward and gains as run_episode); with floating hands the
    hand follows that segment in pose space. A scripted trajectory sent sample by sample is
    followed closely but not bit-identically to run_episode, whose spline looks ahead.

    Observation (observation_space, Box (15,) float64):
        [0:6]    tool pose now (x y z, roll pitch yaw wrapped to [-pi, pi]), torso frame
        [6:9]    tool velocity (m/s), the mean over the last step (0 after reset)
        [9:12]   container frame origin (centre of its bottom), torso frame
        [12:15]  fractions of the balls in the cup, in the container, spilled (in [0, 1])

    Reward: the change of (balls_in_container - balls_spilled) in the step, so an episode's
    return is balls_in_container - balls_spilled at its end. A ball in the air counts as
    spilled until it lands.

    terminated: the pour is over (info["pour_over"]: no ball is left in the cup and none is in
    flight, as sim::SteppedEpisode::LivePour classifies them: every ball is in the container,
    or outside it below its rim away from the cup, or at rest, so no count can change any
    more; balls may still be rolling or falling to the floor), or the simulation stopped (a
    MuJoCo warning), or with terminate_on_failure an IK failure or torque limit.
    info["termination_reason"] says which ("success: ..." when every ball went into the
    container, "pour over: ..." otherwise, the stop reason, "IK failure: ...", "torque limit:
    ..."), None while the episode runs; info["is_success"] is pour_over with no ball spilled.
    truncated: max_steps steps were taken. step() after either raises RuntimeError until
    reset().

    info: balls_total, balls_in_container, balls_spilled, balls_in_cup, balls_in_flight,
    pour_over, is_success, time_s, steps (reset adds seed, the layout seed), and after a step
    tracking_error_m (distance of the tool from the target at the step's end),
    saturated_steps, ik_converged, issues [{"sample": step, "what": text}, ...] (the shape of
    every issue list in ltldmp), stop_reason, action_clipped, termination_reason.

    render() -> (H, W, 3) uint8 with render_mode "rgb_array". Determinism: the same seed and
    actions give bit-identical observations; reset(seed) rebuilds the layout of that seed.
    close() (or leaving a `with` block) releases the simulation and the renderer.
    """

    _task = "pour"
    observation_shape = (15,)
    # The observation's parts by name (robomimic's obs/<key>; ltldmp record writes the same).
    observation_keys = (("tool_pose", 6), ("tool_velocity", 3), ("container", 3),
                        ("ball_fractions", 3))

    def __init__(self, scene="scenes/pour.yaml", seed=0, carrier="pr2", max_steps=None,
                 control_period_s=None, settle_s=0.2, render_size=(480, 640),
                 camera="overview", render_mode=None, action_mode="absolute",
                 out_of_bounds="clip", max_delta_m=0.05, max_delta_rad=0.25,
                 terminate_on_failure=False):
        super().__init__(scene, seed, carrier, max_steps, control_period_s, settle_s,
                         render_size, camera, render_mode, action_mode, out_of_bounds,
                         max_delta_m, max_delta_rad, terminate_on_failure)

    def _metrics(self):
        metrics = dict(self._episode.metrics())
        metrics["balls_in_flight"] = self._episode.balls_in_flight()
        metrics["pour_over"] = metrics["balls_in_cup"] == 0 and metrics["balls_in_flight"] == 0
        metrics["is_success"] = metrics["pour_over"] and \
            metrics["balls_in_container"] == metrics["balls_total"]
        return metrics

    def _task_end(self, info):
        if not info["pour_over"]:
            return None
        return (f"{'success' if info['is_success'] else 'pour over'}: no ball is left in the cup "
                f"or in flight ({info['balls_in_container']} in the container, "
                f"{info['balls_spilled']} spilled)")

    def _observation_bounds(self):
        low, high = super()._observation_bounds()
        low[12:15], high[12:15] = 0.0, 1.0
        return low, high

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
    __doc__ = """The reach task as a closed-loop environment with Gymnasium's interface (a
    gymnasium.Env when gymnasium is importable; it is not needed).

        with ltldmp.sim.ReachEnv(seed=0, carrier="floating_hands") as env:
            obs, info = env.reset(seed=3)
            obs, reward, terminated, truncated, info = env.step(tool_pose_target)

    """ + _ENV_PARAMETERS + """

    Action, control period, seeding, clipping and termination on failure as PourEnv. A reset
    takes milliseconds, a step about 1 ms with the PR-2 and 0.1 ms with floating hands.

    Observation (observation_space, Box (18,) float64):
        [0:6]    tool pose now (x y z, roll pitch yaw wrapped to [-pi, pi]), torso frame
        [6:9]    tool velocity (m/s), the mean over the last step (0 after reset)
        [9:12]   red cube centre (the target), torso frame
        [12:15]  purple bowl centre (to avoid)
        [15:18]  green cube centre (to visit)

    Reward per step: -(distance of the tool to the red cube, m) - 1 if the tool is inside the
    bowl's radius (bowl_radius_m of the layout) of its centre.

    terminated: the simulation stopped, or (terminate_on_failure) an IK failure or torque
    limit. There is no success termination: the task's metrics are of the whole path (end at
    the red cube, having visited the green one and kept clear of the bowl), so reaching the
    cube early does not end it; the episode is truncated after max_steps.

    info: the reach metrics of the path so far, as run_episode's (final_target_distance_m is
    the distance now, reached_target, min_bowl_distance_m, bowl_clearance_m,
    min_green_distance_m, visited_green), time_s, steps, and after a step as PourEnv's.
    render(), close() and determinism as PourEnv.
    """

    _task = "reach"
    observation_shape = (18,)
    observation_keys = (("tool_pose", 6), ("tool_velocity", 3), ("red_cube", 3), ("bowl", 3),
                        ("green_cube", 3))

    def __init__(self, scene="scenes/reach.yaml", seed=0, carrier="pr2", max_steps=None,
                 control_period_s=None, settle_s=0.2, render_size=(480, 640),
                 camera="overview", render_mode=None, action_mode="absolute",
                 out_of_bounds="clip", max_delta_m=0.05, max_delta_rad=0.25,
                 terminate_on_failure=False):
        super().__init__(scene, seed, carrier, max_steps, control_period_s, settle_s,
                         render_size, camera, render_mode, action_mode, out_of_bounds,
                         max_delta_m, max_delta_rad, terminate_on_failure)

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




_TASKS = {"pour": PourEnv, "reach": ReachEnv}
_VECTORIZATIONS = ("sync", "subprocess")


def make_vec(task, n, *, vectorization="sync", seed=None, context="spawn", **env_kwargs):
    """n environments of `task` ("pour": PourEnv, "reach": ReachEnv) as one vector env with
    Gymnasium's vector API (ltldmp.vector's docstring: shapes, infos, next-step autoreset).

    vectorization  "sync" (SyncVectorEnv: one after the other in this process) or
                   "subprocess" (SubprocVectorEnv: a worker process each, all at once;
                   context: the multiprocessing start method, "spawn" or "forkserver")
    seed           env i is constructed with seed + i (None: seed i), as reset(seed=s) seeds
                   env i with s + i
    env_kwargs     the environments' other constructor arguments (scene, carrier, ...)

        with ltldmp.sim.make_vec("pour", 4, vectorization="subprocess", seed=0) as envs:
            obs, infos = envs.reset(seed=3)          # obs (4, 15)
            obs, rewards, terminated, truncated, infos = envs.step(actions)  # actions (4, 6)
    """
    from . import vector
    if task not in _TASKS:
        raise ValueError(f"task: expected 'pour' or 'reach', got {task!r}")
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
        raise ValueError(f"n: expected an integer >= 1, got {n!r}")
    if vectorization not in _VECTORIZATIONS:
        raise ValueError(f"vectorization: expected 'sync' or 'subprocess', got "
                         f"{vectorization!r}")
    first = 0 if seed is None else check_seed(seed)
    if first + int(n) > _SEED_LIMIT:
        raise ValueError(f"seed: seed + n - 1 must be below 2**64, got seed {first}, n {n}")
    makers = [functools.partial(_TASKS[task], seed=first + i, **env_kwargs) for i in range(n)]
    if vectorization == "sync":
        return vector.SyncVectorEnv(makers)
    return vector.SubprocVectorEnv(makers, context=context)


from .hdf5 import RecordEpisode, export_hdf5, load_demonstrations, load_hdf5  # noqa: E402
