"""robomimic HDF5 files: what ltldmp writes (C++ through export_hdf5 and `ltldmp record`) read
by h5py with the documented shapes, dtypes and attributes (docs/hdf5.md); files written by
h5py in that layout read back by ltldmp and trained on (`ltldmp run` with the robot kind's
`demonstrations`); the recorder's round trip; bad files reported with the file and dataset."""

import json
import os
import subprocess

import h5py
import numpy as np
import pytest

import ltldmp
import ltldmp.sim as sim

BINARY = os.environ.get("LTLDMP_BINARY")
SCENE = "scenes/reach.yaml"  # the cheapest scene: a step is about 1 ms


def _record(tmp_path, seed=0, count=2, extra=()):
    path = tmp_path / "record.hdf5"
    subprocess.run([BINARY, "record", "--scene", str(sim.data_dir() / SCENE), "--seed", str(seed),
                    "--count", str(count), "--out", str(path), "--valid-fraction", "0.34",
                    *extra], check=True, capture_output=True, text=True)
    return path


def _recorded_episode(carrier="floating_hands", seed=2, frames=False):
    env = sim.RecordEpisode(sim.ReachEnv(carrier=carrier, max_steps=120,
                                         render_mode="rgb_array" if frames else None,
                                         render_size=(32, 40)), record_frames=frames)
    demo = sim.demonstration(SCENE, seed=seed)
    env.reset(seed=seed)
    for t in range(120):
        env.step(demo[min(t, len(demo) - 1)])
    return env


@pytest.mark.skipif(not BINARY, reason="LTLDMP_BINARY is not set (ctest sets it)")
def test_h5py_reads_what_ltldmp_record_wrote_with_the_documented_layout(tmp_path):
    path = _record(tmp_path, count=3, extra=["--camera", "overview", "--image-size", "40x32"])
    with h5py.File(path, "r") as f:
        data = f["data"]
        assert data.attrs["total"] == 3 * 120
        env_args = json.loads(data.attrs["env_args"])
        assert env_args["env_name"] == "reach" and env_args["type"] == 2
        assert env_args["env_kwargs"]["carrier"] == "pr2"
        state = env_args["ltldmp"]["state"]
        size = sum(state.values())
        assert list(state) == ["time", "qpos", "qvel", "act", "mocap_pos", "mocap_quat"]
        assert sorted(data) == ["demo_0", "demo_1", "demo_2"]
        for i in range(3):
            demo = data[f"demo_{i}"]
            n = demo.attrs["num_samples"]
            assert n == 120 and demo.attrs["layout_seed"] == i and demo.attrs["plan_samples"] == 100
            assert demo["actions"].shape == (n, 6) and demo["actions"].dtype == np.float64
            assert demo["rewards"].shape == (n,) and demo["rewards"].dtype == np.float64
            assert demo["dones"].shape == (n,) and demo["dones"].dtype == np.int64
            assert list(demo["dones"][:]) == [0] * (n - 1) + [1]
            assert demo["states"].shape == (n, size) and demo["states"].dtype == np.float64
            for group in ("obs", "next_obs"):
                shapes = {key: (demo[group][key].shape, demo[group][key].dtype)
                          for key in demo[group]}
                assert shapes == {"tool_pose": ((n, 6), np.float64),
                                  "tool_velocity": ((n, 3), np.float64),
                                  "red_cube": ((n, 3), np.float64), "bowl": ((n, 3), np.float64),
                                  "green_cube": ((n, 3), np.float64),
                                  "overview_image": ((n, 32, 40, 3), np.uint8)}
            # next_obs is obs one step on; the actions are the scripted demonstration, held.
            np.testing.assert_array_equal(demo["next_obs/tool_pose"][:-1], demo["obs/tool_pose"][1:])
            scripted = sim.demonstration(SCENE, seed=i)
            np.testing.assert_array_equal(demo["actions"][:100], scripted)
            np.testing.assert_array_equal(demo["actions"][100:], np.repeat(scripted[-1:], 20, 0))
            # The state's time advances one control period per step.
            np.testing.assert_allclose(np.diff(demo["states"][:, 0]), 0.05, atol=1e-9)
        assert list(f["mask/train"][:]) == [b"demo_0", b"demo_1"]
        assert list(f["mask/valid"][:]) == [b"demo_2"]
        assert f["mask/train"].dtype.kind == "S"


def test_recorder_export_and_load_round_trip(tmp_path):
    env = _recorded_episode(frames=True)
    assert len(env.episodes) == 1  # truncated after max_steps=120: complete
    episode = env.episodes[0]
    assert episode["actions"].shape == (120, 6) and episode["states"].shape[0] == 120
    assert episode["obs"]["overview_image"].shape == (120, 32, 40, 3)
    path = tmp_path / "py.hdf5"
    sim.export_hdf5(path, env)
    data = sim.load_hdf5(path)
    assert data["env_args"]["env_name"] == "reach"
    assert data["env_args"]["env_kwargs"]["carrier"] == "floating_hands"
    assert data["train"] == ["demo_0"] and data["valid"] == []
    (demo,) = data["demos"]
    assert demo["name"] == "demo_0" and demo["attributes"] == {"layout_seed": 2}
    for key in ("actions", "rewards", "dones", "states"):
        np.testing.assert_array_equal(demo[key], episode[key])
    for group in ("obs", "next_obs"):
        assert demo[group].keys() == episode[group].keys()
        for key, value in episode[group].items():
            assert demo[group][key].dtype == value.dtype
            np.testing.assert_array_equal(demo[group][key], value)
    # The flat observation is the keys' parts in order.
    keys = sim.ReachEnv.observation_keys
    assert sum(size for _, size in keys) == sim.ReachEnv.observation_shape[0]


@pytest.mark.skipif(not BINARY, reason="LTLDMP_BINARY is not set (ctest sets it)")
def test_python_recorder_and_ltldmp_record_agree(tmp_path):
    """The same scripted demonstration stepped by the Python environment and by `ltldmp record`:
    the same actions, states and observations, bit for bit; rewards to rounding (numpy's norm
    and Eigen's sum in different orders)."""
    python = _recorded_episode(carrier="pr2", seed=1).episodes[0]
    path = _record(tmp_path, seed=1, count=1)
    (recorded,) = sim.load_hdf5(path)["demos"]
    for key in ("actions", "dones", "states"):
        np.testing.assert_array_equal(recorded[key], python[key])
    np.testing.assert_allclose(recorded["rewards"], python["rewards"], rtol=1e-14, atol=1e-15)
    for group in ("obs", "next_obs"):
        for key, value in python[group].items():
            np.testing.assert_array_equal(recorded[group][key], value)


def _write_h5py_reach(path, seeds, samples=100, mask=True):
    """A file in robomimic's layout written by h5py alone: float32 actions, bool dones, states
    of any width, the scripted reach demonstrations as actions."""
    with h5py.File(path, "w") as f:
        data = f.create_group("data")
        total = 0
        for i, seed in enumerate(seeds):
            poses = sim.demonstration(SCENE, seed=seed)
            if samples != len(poses):  # another rate: the same path at `samples` samples
                t = np.linspace(0, 1, samples)
                poses = np.stack([np.interp(t, np.linspace(0, 1, len(poses)), poses[:, c])
                                  for c in range(6)], axis=1)
            demo = data.create_group(f"demo_{i}")
            demo.attrs["num_samples"] = samples
            demo.attrs["layout_seed"] = seed
            demo.attrs["model_file"] = "<mujoco/>"  # robomimic's string attribute, ignored
            demo.create_dataset("actions", data=poses)
            demo.create_dataset("rewards", data=np.zeros(samples, dtype=np.float32))
            demo.create_dataset("dones", data=np.arange(samples) == samples - 1)
            demo.create_dataset("states", data=np.zeros((samples, 3)))
            demo.create_dataset("obs/tool_pose", data=poses.astype(np.float32))
            total += samples
        data.attrs["total"] = total
        data.attrs["env_args"] = json.dumps({"env_name": "reach", "type": 2, "env_kwargs": {}})
        if mask:
            f.create_dataset("mask/train", data=np.array([f"demo_{i}" for i in
                                                          range(len(seeds))], dtype="S"))
            f.create_dataset("mask/valid", data=np.array([], dtype="S6"))


def test_a_file_written_by_h5py_loads_into_demonstrations(tmp_path):
    path = tmp_path / "h5py.hdf5"
    _write_h5py_reach(path, [0, 1])
    data = sim.load_hdf5(path)
    assert [d["name"] for d in data["demos"]] == ["demo_0", "demo_1"]
    demo = data["demos"][0]
    assert demo["actions"].dtype == np.float64 and demo["dones"].dtype == np.int64
    assert list(demo["dones"][-2:]) == [0, 1]
    assert demo["attributes"] == {"layout_seed": 0}
    assert demo["obs"]["tool_pose"].dtype == np.float64  # float32 in the file
    demos = sim.load_demonstrations(path, SCENE)
    assert [d["layout_seed"] for d in demos] == [0, 1]
    np.testing.assert_array_equal(demos[1]["poses"], sim.demonstration(SCENE, seed=1))
    # Another number of samples is resampled to the scene's 100.
    _write_h5py_reach(tmp_path / "slow.hdf5", [0], samples=199)
    (resampled,) = sim.load_demonstrations(tmp_path / "slow.hdf5", SCENE)
    np.testing.assert_allclose(resampled["poses"], sim.demonstration(SCENE, seed=0), atol=1e-3)


def _experiment(tmp_path, demonstrations):
    text = ("name: hdf5_train\nkind: robot\nsettings:\n  task: reach\n"
            "  carrier: floating_hands\n  epochs: 20\n  train_scenes: 2\n"
            "  save_trajectories: false\n")
    if demonstrations:
        text += f"  demonstrations: {demonstrations}\n"
    text += "grid:\n  mode: [unconstrained]\n"
    path = tmp_path / ("with.yaml" if demonstrations else "without.yaml")
    path.write_text(text)
    return path


def test_a_file_written_by_h5py_trains(tmp_path):
    """ltldmp run on the h5py file's demonstrations: the same runs as on the scripted ones of
    the same layouts (seed 0's training layouts are 0 and 1), so the same numbers."""
    path = tmp_path / "h5py.hdf5"
    _write_h5py_reach(path, [0, 1])
    (given,) = ltldmp.run(str(_experiment(tmp_path, path)), out=str(tmp_path / "with"))
    (scripted,) = ltldmp.run(str(_experiment(tmp_path, None)), out=str(tmp_path / "without"))
    assert float(given["planned_imitation"]) >= 0
    for column in ("planned_imitation", "planned_constraint_soft", "bowl_distance_m"):
        assert given[column] == scripted[column], column


def test_record_setting_writes_the_runs_rollouts(tmp_path):
    experiment = _experiment(tmp_path, None)
    experiment.write_text(experiment.read_text().replace("  save_trajectories: false\n",
                                                         "  record: true\n"))
    ltldmp.run(str(experiment), out=str(tmp_path / "out"))
    (episodes,) = list((tmp_path / "out" / "files").glob("*/episodes.hdf5"))
    data = sim.load_hdf5(episodes)
    assert [d["attributes"]["layout_seed"] for d in data["demos"]] == [0, 1]
    planned = sim.read_trajectory_csv(episodes.parent / "planned-0.csv")[0]
    np.testing.assert_array_equal(data["demos"][0]["actions"][:100], planned)


def test_bad_files_name_the_file_and_the_dataset(tmp_path):
    text = tmp_path / "notes.hdf5"
    text.write_text("not hdf5")
    with pytest.raises(ValueError, match=r"notes.hdf5: not an HDF5 file"):
        sim.load_hdf5(text)
    with pytest.raises(ValueError, match=r"missing.hdf5: no such file"):
        sim.load_hdf5(tmp_path / "missing.hdf5")
    empty = tmp_path / "empty.hdf5"
    with h5py.File(empty, "w") as f:
        f.create_group("other")
    with pytest.raises(ValueError, match=r"empty.hdf5: no group data"):
        sim.load_hdf5(empty)
    path = tmp_path / "bad.hdf5"

    def broken(change):
        _write_h5py_reach(path, [0, 1])
        with h5py.File(path, "a") as f:
            change(f)

    broken(lambda f: (f.__delitem__("data/demo_1/rewards"),
                      f.create_dataset("data/demo_1/rewards", data=np.zeros(99))))
    with pytest.raises(ValueError, match=r"bad.hdf5: data/demo_1/rewards: expected shape "
                                         r"\(100,\), got \(99,\)"):
        sim.load_hdf5(path)
    broken(lambda f: f.__delitem__("data/demo_0/actions"))
    with pytest.raises(ValueError, match=r"bad.hdf5: data/demo_0/actions: no such dataset"):
        sim.load_hdf5(path)
    broken(lambda f: f["data"].attrs.__setitem__("total", 7))
    with pytest.raises(ValueError, match=r"data: attribute total is 7 but the demos have 200"):
        sim.load_hdf5(path)
    broken(lambda f: (f.__delitem__("mask/valid"),
                      f.create_dataset("mask/valid", data=np.array([b"demo_9"]))))
    with pytest.raises(ValueError, match=r"mask/valid: names 'demo_9', which is not a demo"):
        sim.load_hdf5(path)
    broken(lambda f: f["data/demo_1"].attrs.__delitem__("layout_seed"))
    with pytest.raises(ValueError, match=r"data/demo_1: expected the attribute layout_seed"):
        sim.load_demonstrations(path, SCENE)
    with pytest.raises(ValueError, match=r"obs/container: an observation of the pour task"):
        broken(lambda f: f.create_dataset("data/demo_0/obs/container", data=np.zeros((100, 3))))
        sim.load_demonstrations(path, SCENE)


def test_export_refuses_bad_episodes_and_existing_files(tmp_path):
    episode = _recorded_episode().episodes[0]
    path = tmp_path / "a.hdf5"
    sim.export_hdf5(path, [episode], valid_fraction=0.0)
    with pytest.raises(ValueError, match=r"a.hdf5: exists; pass overwrite"):
        sim.export_hdf5(path, [episode])
    sim.export_hdf5(path, [episode, episode], overwrite=True, valid_fraction=0.5)
    assert sim.load_hdf5(path)["valid"] == ["demo_1"]
    bad = dict(episode, rewards=episode["rewards"][:-1])
    with pytest.raises(ValueError, match=r"demo_1/rewards: expected 120 values"):
        sim.export_hdf5(tmp_path / "b.hdf5", [episode, bad])
    with pytest.raises(ValueError, match=r"episodes\[0\]: missing 'states'"):
        sim.export_hdf5(tmp_path / "b.hdf5", [{k: v for k, v in episode.items() if k != "states"}])
    nan = dict(episode, actions=np.full_like(episode["actions"], np.nan))
    with pytest.raises(ValueError, match=r"demo_0/actions: expected finite numbers, got NaN"):
        sim.export_hdf5(tmp_path / "b.hdf5", [nan])
    assert not (tmp_path / "b.hdf5").exists()
