"""ltldmp.run against `ltldmp run` of the same experiment file."""

import subprocess

import pytest

import ltldmp

# A smaller cut of experiments/paper/quick_one_shot.yaml (same kind and settings, fewer runs and
# epochs), so the comparison takes seconds.
SMALL_ONE_SHOT = """\
name: small_one_shot
kind: two_d
settings:
  train_count: 1
  test_count: 0
  epochs: 30
  eta: 1
  gamma: 0.005
  spec_variant: paper
  log_every: 10
grid:
  task: [avoid, slow]
  mode: [unconstrained, train]
  seed: {from: 0, count: 1}
table:
  group_by: [task, mode]
  columns: [train_imitation, train_constraint_soft, train_constraint_exact, train_satisfied]
"""


def test_run_returns_the_rows_of_the_cli_run(ltldmp_binary, tmp_path, capsys):
    experiment = tmp_path / "small.yaml"
    experiment.write_text(SMALL_ONE_SHOT)
    subprocess.run([ltldmp_binary, "run", str(experiment), "--out", str(tmp_path / "cli"),
                    "--jobs", "2"], check=True, capture_output=True)
    cli = ltldmp.experiments.read_results(tmp_path / "cli" / "results.csv")
    rows = ltldmp.run(experiment, out=tmp_path / "py", jobs=2)
    progress = capsys.readouterr().err  # one line per run, through sys.stderr
    assert "task=avoid,mode=train,seed=0" in progress and "task=slow" in progress
    assert len(rows) == len(cli) == 4
    assert [row["run"] for row in rows] == [row["run"] for row in cli]
    for ours, theirs in zip(rows, cli):
        assert set(ours) == set(theirs)
        for column in ours:
            if "seconds" not in column and column != "realtime_factor":  # wall time
                assert ours[column] == theirs[column], (ours["run"], column)
    assert all(row["status"] == "ok" for row in rows)
    assert isinstance(rows[0]["train_constraint_soft"], float)
    # A second call finds every run done and returns the same rows.
    assert ltldmp.run(experiment, out=tmp_path / "py") == rows


def test_bad_experiments_are_value_errors(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(SMALL_ONE_SHOT.replace("epochs: 30", "epoch: 30"))
    with pytest.raises(ValueError, match=r"bad.yaml:\d+:\d+: .*epoch"):
        ltldmp.run(bad, out=tmp_path / "out")
    with pytest.raises(ValueError, match="--jobs: expected an integer >= 1, got 0"):
        ltldmp.run(bad, out=tmp_path / "out", jobs=0)
    with pytest.raises(ValueError, match="--shard: expected K/N"):
        ltldmp.run(bad, out=tmp_path / "out", shard="3/2")
    with pytest.raises(ValueError, match="nothing.yaml"):
        ltldmp.run(tmp_path / "nothing.yaml", out=tmp_path / "out")


def test_build_info_is_what_the_cli_and_the_run_records_say(ltldmp_binary, tmp_path):
    info = ltldmp.build_info()
    version = subprocess.run([ltldmp_binary, "--version"], check=True, capture_output=True,
                             text=True).stdout.splitlines()
    assert version == ["ltldmp " + info["version"], "commit " + info["commit"],
                       "build " + info["build"], "cpu " + info["cpu"]]
    experiment = tmp_path / "small.yaml"
    experiment.write_text(SMALL_ONE_SHOT.replace("task: [avoid, slow]", "task: [avoid]")
                          .replace("mode: [unconstrained, train]", "mode: [unconstrained]"))
    (row,) = ltldmp.run(experiment, out=tmp_path / "py")
    assert (row["commit"], row["build"], row["cpu"]) == (info["commit"], info["build"],
                                                         info["cpu"])


INTERRUPTED = """\
import sys
import ltldmp
try:
    ltldmp.run(sys.argv[1], out=sys.argv[2], jobs=1)
except KeyboardInterrupt:
    print("KeyboardInterrupt")
"""


def test_ctrl_c_stops_the_run_and_keeps_the_finished_runs(tmp_path):
    import os
    import signal
    import sys

    experiment = tmp_path / "many.yaml"
    experiment.write_text(SMALL_ONE_SHOT.replace("seed: {from: 0, count: 1}",
                                                 "seed: {from: 0, count: 10}")
                          .replace("task: [avoid, slow]", "task: [avoid]")
                          .replace("mode: [unconstrained, train]", "mode: [train]")
                          .replace("epochs: 30", "epochs: 600"))  # runs of a few 0.1 s
    script = tmp_path / "interrupted.py"
    script.write_text(INTERRUPTED)
    child = subprocess.Popen([sys.executable, str(script), str(experiment), str(tmp_path / "out")],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                             env=dict(os.environ))
    lines = []
    for line in child.stderr:  # Ctrl-C once the first run has finished
        lines.append(line)
        if "] ok " in line:
            child.send_signal(signal.SIGINT)
            break
    stdout, rest = child.communicate(timeout=120)
    lines.append(rest)
    assert child.returncode == 0, "".join(lines)
    assert stdout.strip() == "KeyboardInterrupt"
    rows = ltldmp.experiments.read_results(tmp_path / "out" / "results.csv")
    assert 1 <= len(rows) < 10, "".join(lines)  # 10 runs in the grid: it stopped
    assert all(row["status"] == "ok" for row in rows)
    assert "runs of this shard were not started" in "".join(lines)
    # Running again does the rest.
    assert len(ltldmp.run(experiment, out=tmp_path / "out", jobs=2)) == 10
