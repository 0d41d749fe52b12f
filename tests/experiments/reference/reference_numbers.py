#!/usr/bin/env python3
"""Runs fixed-seed cases through the built `ltldmp` and compares their numbers, digit for digit,
with those the portable build recorded in this folder (reference/<baseline>/).

    reference_numbers.py LTLDMP SOURCE_DIR WORK_DIR BASELINE BUILD_FLAGS [--update]

The numbers of a build depend on its compiler, flags and CPU features, so the reference is kept
for one build: the default one (CMakeLists.txt), whose compiler and flags <baseline>/build.txt
records; any other build exits 77 (ctest: skipped) saying why. --update rewrites the reference
from this build, after a change that is meant to change numbers.

Cases: the first shard of quick_one_shot and of Table I (training: DMP, network, LTL loss,
Adam, adversary, Ceres refinement; Table I's patrol run is sensitive to fused multiply-adds and
vector code, so a change of flags shows there first); Table I's third shard, whose refined
steady run is the first to move when the compiler lays out the Jet loss pass differently; the scripted pour demonstration executed
by the PR-2 (MuJoCo, controller, ball counts); the reach demonstration executed by the floating
hands. Compared: every column or key except wall-clock time and the
provenance columns (commit, build, cpu), which differ between builds by design.
"""
import csv
import io
import json
import os
import shutil
import subprocess
import sys

SKIP = 77
# Columns and keys that are not numbers of the method: wall-clock time (every "*seconds" but
# the simulated time) and where it ran.
PROVENANCE = {"commit", "build", "cpu"}


def ignored(name):
    return (name in PROVENANCE or name == "realtime_factor" or
            (name.endswith("seconds") and name != "sim_seconds"))


def run(command):
    result = subprocess.run(command, capture_output=True, text=True)
    if result.returncode != 0:
        sys.exit("failed (exit %d): %s\n%s%s" % (result.returncode, " ".join(command),
                                                  result.stdout, result.stderr))
    return result.stdout


def results_table(path):
    """results.csv without the ignored columns, as CSV text."""
    with open(path, newline="") as file:
        rows = list(csv.reader(file))
    keep = [i for i, column in enumerate(rows[0]) if not ignored(column)]
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    for row in rows:
        writer.writerow([row[i] for i in keep])
    return out.getvalue()


def episode_json(text):
    episode = json.loads(text)
    for key in [key for key in episode if ignored(key)]:
        del episode[key]
    return json.dumps(episode, indent=1, sort_keys=True) + "\n"


def cases(ltldmp, source, work):
    """(file name, text) of every case."""
    for name, shard in (("quick_one_shot", "1/12"), ("table1_one_shot", "1/80"),
                        ("table1_one_shot", "3/80")):
        out = os.path.join(work, name)
        shutil.rmtree(out, ignore_errors=True)
        run([ltldmp, "run", os.path.join(source, "experiments/paper", name + ".yaml"),
             "--out", out, "--shard", shard, "--jobs", "1"])
        yield "%s_shard%s.csv" % (name, shard.split("/")[0]), results_table(
            os.path.join(out, "results.csv"))
    for task, carrier in (("pour", "pr2"), ("reach", "floating_hands")):
        scene = os.path.join(source, "scenes", task + ".yaml")
        demo = os.path.join(work, task + "_demo.csv")
        run([ltldmp, "demo", "--scene", scene, "--seed", "0", "--out", demo])
        episode = run([ltldmp, "sim", "--scene", scene, "--seed", "0", "--carrier", carrier,
                       "--trajectory", demo, "--json"])
        yield "%s_%s_seed0.json" % (task, carrier), episode_json(episode)


def main(argv):
    if len(argv) not in (6, 7) or (len(argv) == 7 and argv[6] != "--update"):
        sys.exit(__doc__)
    ltldmp, source, work, baseline, flags = argv[1:6]
    update = len(argv) == 7
    here = os.path.dirname(os.path.abspath(__file__))
    folder = os.path.join(here, baseline)
    build_file = os.path.join(folder, "build.txt")
    recorded = open(build_file).read().strip() if os.path.exists(build_file) else None
    if not update and recorded != flags:
        print("skipped: the reference numbers are those of the build `%s`; this build is `%s`"
              % (recorded or "(none recorded for %s)" % baseline, flags))
        return SKIP
    os.makedirs(work, exist_ok=True)
    if update:
        os.makedirs(folder, exist_ok=True)
        with open(build_file, "w") as file:
            file.write(flags + "\n")
    failures = []
    for name, text in cases(ltldmp, source, work):
        path = os.path.join(folder, name)
        if update:
            with open(path, "w") as file:
                file.write(text)
            print("wrote", path)
            continue
        with open(path) as file:
            expected = file.read()
        if text != expected:
            got = os.path.join(work, name)
            with open(got, "w") as file:
                file.write(text)
            failures.append("%s differs from the reference: diff %s %s" % (name, path, got))
        else:
            print("same numbers:", name)
    if failures:
        print("\n".join(failures))
        print("This build (%s) no longer reproduces the reference numbers. If the change was "
              "meant to change results, rerun with --update and say so in the commit." % flags)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
