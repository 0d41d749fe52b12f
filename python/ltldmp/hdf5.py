"""Episodes in robomimic's HDF5 layout (docs/hdf5.md), through ltldmp's C++ writer and reader
(robomimic/dataset.h): the same files `ltldmp record` and the robot kind's `record: true`
write, and that the robot kind's `demonstrations: FILE.hdf5` trains on.

    env = ltldmp.sim.RecordEpisode(ltldmp.sim.ReachEnv(carrier="floating_hands"))
    obs, info = env.reset(seed=3)
    for pose in ltldmp.sim.demonstration("scenes/reach.yaml", seed=3):
        obs, reward, terminated, truncated, info = env.step(pose)
    ltldmp.sim.export_hdf5("reach.hdf5", env, valid_fraction=0.1)
    data = ltldmp.sim.load_hdf5("reach.hdf5")       # {"env_args", "demos", "train", "valid"}

These names are also in ltldmp.sim.
"""

import json
import os

import numpy as np

from ._ltldmp import build_info as _build_info
from ._ltldmp import sim as _sim

__all__ = ["RecordEpisode", "export_hdf5", "load_hdf5", "load_demonstrations"]


def _split(obs, keys):
    """The flat observation as {key: part} by the environment's observation_keys."""
    parts, start = {}, 0
    for key, size in keys:
        parts[key] = np.array(obs[start:start + size], dtype=np.float64)
        start += size
    return parts


class RecordEpisode:
    """Wraps a PourEnv or ReachEnv (or one with their observation_keys, state() and
    state_layout()) and keeps what robomimic's datasets hold, per step: the observation split
    into named keys (env.observation_keys) before and after the action, the action (as given,
    float64), the reward, done (terminated or truncated, and 1 at the last step of every
    recorded episode), the simulator state before the action (env.state(): MuJoCo time, qpos,
    qvel, act, mocap_pos, mocap_quat) and, with record_frames=True, the rendered frame as
    obs["<camera>_image"] (uint8 H x W x 3; needs render_mode="rgb_array").

    reset() and step() are the wrapped environment's; every other attribute is passed through.
    An episode is complete when it terminates or is truncated, or when reset() or finish() is
    called after at least one step; `episodes` lists the complete ones as dicts in the layout
    export_hdf5 writes (obs, next_obs, actions, rewards, dones, states, attributes with
    layout_seed). `env_args` is the data attribute export_hdf5 writes for them.
    """

    def __init__(self, env, record_frames=False):
        if record_frames and getattr(env, "render_mode", None) != "rgb_array":
            raise ValueError("record_frames: the environment needs render_mode='rgb_array'")
        self.env = env
        self.record_frames = bool(record_frames)
        self.episodes = []
        self._current = None

    def __getattr__(self, name):
        return getattr(self.env, name)

    @property
    def unwrapped(self):
        return self.env.unwrapped

    @property
    def env_args(self):
        """robomimic's env_args of the recorded environment: env_name (the task), type 2
        (robomimic's gym-like environments), env_kwargs (the constructor's arguments) and
        "ltldmp" (observation keys and sizes, the layout of states, the version)."""
        env = self.env.unwrapped
        kwargs = dict(getattr(env, "_arguments", {}))
        if "render_size" in kwargs:
            kwargs["render_size"] = list(kwargs["render_size"])
        return {"env_name": env._task, "type": 2, "env_kwargs": kwargs,
                "ltldmp": {"version": _build_info()["version"],
                           "observation": [{"key": k, "size": s} for k, s in
                                           env.observation_keys],
                           "state": dict(env.state_layout())}}

    def _frame_key(self):
        return f"{self.env.camera}_image"

    def _observe(self, obs):
        parts = _split(obs, self.env.unwrapped.observation_keys)
        if self.record_frames:
            parts[self._frame_key()] = np.asarray(self.env.render(), dtype=np.uint8)
        return parts

    def reset(self, **kwargs):
        self.finish()
        obs, info = self.env.reset(**kwargs)
        self._current = {"obs": [self._observe(obs)], "actions": [], "rewards": [],
                         "dones": [], "states": [np.asarray(self.env.state())],
                         "layout_seed": int(info["seed"])}
        return obs, info

    def step(self, action):
        if self._current is None:
            raise RuntimeError("step() before reset(): call reset() first")
        recorded = action.detach().cpu().numpy() if hasattr(action, "detach") else action
        recorded = np.array(recorded, dtype=np.float64).reshape(-1)
        obs, reward, terminated, truncated, info = self.env.step(action)
        current = self._current
        current["actions"].append(recorded)
        current["rewards"].append(float(reward))
        current["dones"].append(bool(terminated or truncated))
        current["obs"].append(self._observe(obs))
        current["states"].append(np.asarray(self.env.state()))
        if terminated or truncated:
            self.finish()
        return obs, reward, terminated, truncated, info

    def finish(self):
        """Completes the episode under way (if it has a step) and appends it to `episodes`."""
        current, self._current = self._current, None
        if current is None or not current["actions"]:
            return
        dones = np.array(current["dones"], dtype=np.int64)
        dones[-1] = 1
        keys = current["obs"][0].keys()
        stacked = {key: np.stack([o[key] for o in current["obs"]]) for key in keys}
        self.episodes.append({
            "obs": {key: value[:-1] for key, value in stacked.items()},
            "next_obs": {key: value[1:] for key, value in stacked.items()},
            "actions": np.stack(current["actions"]),
            "rewards": np.array(current["rewards"], dtype=np.float64),
            "dones": dones,
            "states": np.stack(current["states"][:-1]),
            "attributes": {"layout_seed": current["layout_seed"]},
        })

    def close(self):
        self.finish()
        self.env.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False


def _numbers(value, name):
    array = np.asarray(value)
    if array.dtype.kind not in "fiub":
        raise ValueError(f"{name}: expected numbers, got dtype {array.dtype}")
    return np.ascontiguousarray(array, dtype=np.float64)


def _observations(obs, name):
    if not isinstance(obs, dict):
        raise ValueError(f"{name}: expected a dict of arrays by key, got {type(obs).__name__}")
    out = {}
    for key, value in obs.items():
        array = np.asarray(value)
        image = array.dtype == np.uint8 and array.ndim == 4 and array.shape[-1] == 3
        out[str(key)] = np.ascontiguousarray(array) if image else \
            _numbers(array, f"{name}[{key!r}]")
    return out


def export_hdf5(path, episodes, env_args=None, valid_fraction=0.0, overwrite=False):
    """Writes `episodes` to `path` in robomimic's layout (docs/hdf5.md): data/demo_<i> per
    episode with obs/<key>, next_obs/<key>, actions, rewards, dones (int64), states (float64) and
    the attributes num_samples and layout_seed; data's attributes total and env_args (JSON);
    mask/train and mask/valid (the last round(valid_fraction * n) episodes are valid).

    episodes   a RecordEpisode (its complete episodes, after finish()) or a list of dicts with
               obs {key: (N, ...)}, actions (N, A), rewards (N,), dones (N,), states (N, S) and
               optionally next_obs and attributes {name: int}; numbers of any float, integer or
               bool dtype are written as float64 (dones as int64), uint8 (N, H, W, 3) arrays as
               images
    env_args   a dict (written as JSON) or a JSON string; None: a RecordEpisode's env_args,
               else {"env_name": "", "type": 2, "env_kwargs": {}}
    overwrite  replace an existing file (else ValueError)

    The file is written atomically (no half-written file is ever seen under `path`). Bad
    shapes, NaN and unknown demo names raise ValueError naming the episode and the array."""
    if isinstance(episodes, RecordEpisode):
        episodes.finish()
        if env_args is None:
            env_args = episodes.env_args
        episodes = episodes.episodes
    if env_args is None:
        env_args = {"env_name": "", "type": 2, "env_kwargs": {}}
    if not isinstance(env_args, str):
        env_args = json.dumps(env_args)
    if isinstance(valid_fraction, bool) or not isinstance(valid_fraction, (int, float)):
        raise ValueError(f"valid_fraction: expected a number in [0, 1), got {valid_fraction!r}")
    converted = []
    for i, episode in enumerate(episodes):
        name = f"episodes[{i}]"
        if not isinstance(episode, dict):
            raise ValueError(f"{name}: expected a dict, got {type(episode).__name__}")
        for key in ("obs", "actions", "rewards", "dones", "states"):
            if key not in episode:
                raise ValueError(f"{name}: missing {key!r}")
        out = {key: _numbers(episode[key], f"{name}[{key!r}]")
               for key in ("actions", "rewards", "dones", "states")}
        out["obs"] = _observations(episode["obs"], f"{name}['obs']")
        if episode.get("next_obs") is not None:
            out["next_obs"] = _observations(episode["next_obs"], f"{name}['next_obs']")
        attributes = {}
        for key, value in dict(episode.get("attributes", {})).items():
            if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
                raise ValueError(f"{name}['attributes'][{key!r}]: expected an integer, got "
                                 f"{value!r}")
            attributes[str(key)] = int(value)
        out["attributes"] = attributes
        converted.append(out)
    _sim._export_hdf5(os.fspath(path), env_args, converted, float(valid_fraction),
                      bool(overwrite))


def load_hdf5(path):
    """Reads a file in robomimic's layout (written by ltldmp, h5py or robomimic) into a dict:
    env_args (parsed from JSON; the text if it is not JSON, "" if absent), demos (in index order:
    dicts of name, obs, next_obs (or None), actions, rewards, dones, states (None where absent),
    attributes {name: int}) and the demo names of mask train and valid ([] without a mask).
    Numbers come back as float64 (whatever type the file stores), dones as int64, images as
    uint8. ValueError naming the file and the dataset for a file that is missing, not HDF5 or
    not in the layout."""
    data = dict(_sim._load_hdf5(os.fspath(path)))
    try:
        data["env_args"] = json.loads(data["env_args"]) if data["env_args"] else ""
    except ValueError:
        pass
    return data


def load_demonstrations(path, scene="scenes/pour.yaml"):
    """The demonstrations the robot kind's `demonstrations` setting trains on, from a robomimic
    HDF5 file: a list of dicts with name, layout_seed, poses ((T, 6) tool poses resampled to the
    scene's episode_samples) and duration_s. Those of mask/train when the file has a mask; a
    demo's plan is its first plan_samples actions (all without the attribute)."""
    from .sim import _scene_path  # late: sim imports this module
    return [{"name": name, "layout_seed": seed, "poses": poses, "duration_s": duration}
            for name, seed, poses, duration in
            _sim._hdf5_demonstrations(os.fspath(path), _scene_path(scene))]
