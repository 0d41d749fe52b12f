"""ltldmp.sim's whole episodes against the command line, and its checks of bad input."""

import json
import subprocess

import numpy as np
import pytest

import ltldmp

# Only these depend on the wall clock.
WALL_CLOCK_KEYS = {"wall_seconds", "realtime_factor"}


def cli_sim(binary, scene, seed, trajectory, carrier, hold="1"):
    command = [binary, "sim", "--scene", str(scene), "--seed", str(seed), "--trajectory",
               str(trajectory), "--carrier", carrier, "--hold", hold, "--json"]
    done = subprocess.run(command, capture_output=True, text=True, check=True)
    return json.loads(done.stdout)


def same_as_cli(python, cli):
    assert set(python) == set(cli) | {"executed", "tracking_error_m"}
    for key, value in cli.items():
        if key not in WALL_CLOCK_KEYS:
            assert python[key] == value, key


@pytest.mark.parametrize("task,carrier,seed", [("pour", "pr2", 3), ("reach", "pr2", 1),
                                               ("reach", "floating_hands", 2)])
def test_scripted_demonstration_equals_ltldmp_sim_json(ltldmp_binary, source_dir, tmp_path,
                                                       task, carrier, seed):
    scene = source_dir / "scenes" / f"{task}.yaml"
    csv = tmp_path / "demo.csv"
    subprocess.run([ltldmp_binary, "demo", "--scene", str(scene), "--seed", str(seed), "--out",
                    str(csv)], check=True, capture_output=True)
    cli = cli_sim(ltldmp_binary, scene, seed, csv, carrier)

    demo = ltldmp.sim.demonstration(scene, seed=seed)
    poses, duration = ltldmp.sim.read_trajectory_csv(csv)
    assert np.array_equal(demo, poses) and demo.dtype == np.float64
    result = ltldmp.sim.run_episode(scene, demo, seed=seed, carrier=carrier)
    same_as_cli(result, cli)
    assert result["samples"] == demo.shape[0] and result["duration_s"] == duration
    assert result["completed"] is True
    if task == "pour":
        assert result["balls_total"] == (result["balls_in_container"] + result["balls_spilled"]
                                         + result["balls_in_cup"])
    # The executed path at the plan's sample period of executed time: (K + 1, 6) with K + 1 >= T
    # (retimed, one more sample for every period the motion took longer), and its errors are
    # the ones the JSON's maximum is of.
    period = duration / (demo.shape[0] - 1)
    rows = max(demo.shape[0], int(np.ceil(result["executed_duration_s"] / period - 1e-9)) + 1)
    assert result["executed"].shape == (rows, 6)
    assert result["tracking_error_m"].shape == (rows,)
    assert result["tracking_error_m"].max() == result["max_tracking_error_m"]
    n = demo.shape[0]
    assert np.abs(result["executed"][:n, :3] - demo[:, :3]).max() < 0.05


def test_a_csv_path_and_a_short_trajectory_equal_the_cli(ltldmp_binary, source_dir, tmp_path):
    # A short piece of the reach demonstration: the path through a CSV written by the package,
    # a duration other than the scene's and a hold other than the default.
    scene = source_dir / "scenes" / "reach.yaml"
    demo = ltldmp.sim.demonstration(scene, seed=5)[:41]
    csv = tmp_path / "short.csv"
    ltldmp.sim.write_trajectory_csv(csv, demo, duration_s=1.5)
    cli = cli_sim(ltldmp_binary, scene, 5, csv, "pr2", hold="0.25")
    from_file = ltldmp.sim.run_episode(scene, csv, seed=5, hold_s=0.25)
    from_array = ltldmp.sim.run_episode(scene, demo, duration_s=1.5, seed=5, hold_s=0.25)
    same_as_cli(from_file, cli)
    same_as_cli(from_array, cli)
    assert cli["duration_s"] == 1.5 and cli["samples"] == 41
    assert np.array_equal(from_file["executed"], from_array["executed"])


def test_render_episode_writes_a_video_with_the_same_metrics(source_dir, tmp_path):
    scene = source_dir / "scenes" / "reach.yaml"
    demo = ltldmp.sim.demonstration(scene, seed=1)[:11]
    video = tmp_path / "reach.mp4"
    recorded = ltldmp.sim.render_episode(scene, demo, duration_s=0.5, seed=1,
                                         carrier="floating_hands", hold_s=0, video=video)
    plain = ltldmp.sim.run_episode(scene, demo, duration_s=0.5, seed=1,
                                   carrier="floating_hands", hold_s=0)
    assert video.stat().st_size > 1000
    for key in plain:
        if key not in WALL_CLOCK_KEYS | {"executed", "tracking_error_m"}:
            assert recorded[key] == plain[key], key
    with pytest.raises(ValueError, match="video: expected a file name ending in .mp4"):
        ltldmp.sim.render_episode(scene, demo, video=tmp_path / "x.avi")


def test_relative_scene_paths_are_found_in_the_data_folder(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    monkeypatch.delenv("LTLDMP_DATA_DIR", raising=False)
    info = ltldmp.sim.scene_info("scenes/reach.yaml")
    assert info["task"] == "reach" and info["episode_samples"] >= 2
    assert ltldmp.sim.demonstration("scenes/reach.yaml").shape == (info["episode_samples"], 6)


def test_the_build_trees_data_folder_is_the_checkouts(source_dir, monkeypatch):
    monkeypatch.delenv("LTLDMP_DATA_DIR", raising=False)
    data = ltldmp.sim.data_dir()
    assert data.is_absolute() and data.parts[-2:] == ("share", "ltldmp")
    assert (data / "scenes" / "pour.xml").samefile(source_dir / "scenes" / "pour.xml")
    assert (data / "models" / "pr2" / "pr2.urdf").samefile(
        source_dir / "models" / "pr2" / "pr2.urdf")


def test_ltldmp_data_dir_overrides_the_data_folder(source_dir, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "data" / "scenes").mkdir(parents=True)
    (tmp_path / "data" / "models").mkdir()
    (tmp_path / "data" / "scenes" / "mine.yaml").write_text(
        (source_dir / "scenes" / "reach.yaml").read_text())
    monkeypatch.setenv("LTLDMP_DATA_DIR", str(tmp_path / "data"))
    assert ltldmp.sim.data_dir() == tmp_path / "data"
    # A relative scene missing here is looked up there, and only there.
    assert ltldmp.sim.scene_info("scenes/mine.yaml")["task"] == "reach"
    monkeypatch.setenv("LTLDMP_DATA_DIR", str(tmp_path / "nowhere"))
    with pytest.raises(ValueError, match=r"^LTLDMP_DATA_DIR=.*nowhere: expected a folder holding "
                                         r"ltldmp's data \(scenes/ and models/\), got no such "
                                         r"folder$"):
        ltldmp.sim.data_dir()
    # Without a data folder a relative scene is read as given, and its error names it so.
    with pytest.raises(ValueError, match=r"^scenes/reach\.yaml: cannot read the scene file"):
        ltldmp.sim.scene_info("scenes/reach.yaml")


def test_bad_input_is_a_value_error_with_a_message(source_dir, tmp_path):
    pour = source_dir / "scenes" / "pour.yaml"
    demo = ltldmp.sim.demonstration(pour, seed=0)
    with pytest.raises(ValueError, match=r"trajectory: expected shape \(T, 6\).*got \(100, 5\)"):
        ltldmp.sim.run_episode(pour, demo[:, :5])
    with pytest.raises(ValueError, match=r"got \(1, 6\)"):
        ltldmp.sim.run_episode(pour, demo[:1])
    bad = demo.copy()
    bad[3, 2] = np.nan
    with pytest.raises(ValueError, match=r"trajectory: expected finite values, got NaN at index "
                                         r"\(3, 2\)"):
        ltldmp.sim.run_episode(pour, bad)
    with pytest.raises(ValueError, match="trajectory: expected a float64 array, got dtype float32"):
        ltldmp.sim.run_episode(pour, demo.astype(np.float32))
    with pytest.raises(ValueError, match="carrier: expected 'pr2' or 'floating_hands', "
                                         "got 'hands'"):
        ltldmp.sim.run_episode(pour, demo, carrier="hands")
    with pytest.raises(ValueError, match="execution: expected 'retimed' or 'as_planned', "
                                         "got 'fast'"):
        ltldmp.sim.run_episode(pour, demo, execution="fast")
    with pytest.raises(ValueError, match="duration_s: expected a time > 0 s"):
        ltldmp.sim.run_episode(pour, demo, duration_s=-1)
    with pytest.raises(ValueError, match="hold_after_s: expected >= 0"):
        ltldmp.sim.run_episode(pour, demo, hold_s=-1)
    with pytest.raises(ValueError, match="style: expected 'tip_early' or 'careful', got 'rough'"):
        ltldmp.sim.demonstration(pour, style="rough")
    with pytest.raises(ValueError, match="seed: expected an integer >= 0, got -1"):
        ltldmp.sim.demonstration(pour, seed=-1)
    # A scene file with a misspelt key: the reader's file:line:col message.
    typo = tmp_path / "typo.yaml"
    typo.write_text(pour.read_text().replace("episode_samples:", "episode_sample:"))
    with pytest.raises(ValueError, match=r"typo.yaml:\d+:\d+: .*episode_sample"):
        ltldmp.sim.run_episode(typo, demo)
    with pytest.raises(ValueError, match="missing.yaml"):
        ltldmp.sim.scene_info(tmp_path / "missing.yaml")
    # A CSV carries its duration; a bad CSV names its line.
    csv = tmp_path / "bad.csv"
    csv.write_text("t,x,y,z,roll,pitch,yaw\n0,1,2,3,4,5,6\n0.05,1,2,x,4,5,6\n")
    with pytest.raises(ValueError, match=r"bad.csv:3:.*column 'z': expected a number, got 'x'"):
        ltldmp.sim.run_episode(pour, csv)
    with pytest.raises(ValueError, match="duration_s: a trajectory CSV carries its own duration"):
        ltldmp.sim.run_episode(pour, csv, duration_s=2.0)
