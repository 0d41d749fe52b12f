"""Shared fixtures of the Python tests: where the repository and the ltldmp binary are.

ctest runs these with PYTHONPATH=<build>/python, LTLDMP_BINARY=<the ltldmp program> and
LTLDMP_SOURCE_DIR=<the repository>.
"""

import json
import os
import pathlib
import subprocess

import pytest


@pytest.fixture(scope="session")
def source_dir():
    return pathlib.Path(os.environ.get("LTLDMP_SOURCE_DIR", pathlib.Path(__file__).parents[2]))


@pytest.fixture(scope="session")
def ltldmp_binary():
    path = os.environ.get("LTLDMP_BINARY")
    if not path:
        pytest.skip("LTLDMP_BINARY is not set (ctest sets it)")
    return path


@pytest.fixture(scope="session")
def check(ltldmp_binary):
    """Runs `ltldmp check --json` and returns its dict."""

    def run(formula, trace, lets=(), soft="mean", gamma=0.005, extra=()):
        command = [ltldmp_binary, "check", "--formula", formula, "--trace", str(trace),
                   "--soft", soft, "--gamma", repr(gamma), "--json", *extra]
        for let in lets:
            command += ["--let", let]
        done = subprocess.run(command, capture_output=True, text=True, check=True)
        return json.loads(done.stdout)

    return run


# A pour scene with few balls (the checker resets it often; the scene's 100 balls take 0.5 s a
# reset with the PR-2).
SMALL_POUR = """\
task: pour
pour:
  ball_count: 12
  settle_s: 0.3
"""


@pytest.fixture(scope="session")
def reach_scene(source_dir):
    return source_dir / "scenes" / "reach.yaml"


@pytest.fixture(scope="session")
def small_pour(tmp_path_factory):
    path = tmp_path_factory.mktemp("scenes") / "small_pour.yaml"
    path.write_text(SMALL_POUR)
    return path
