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

    def run(formula, trace, lets=(), soft="mean", gamma=0.005):
        command = [ltldmp_binary, "check", "--formula", formula, "--trace", str(trace),
                   "--soft", soft, "--gamma", repr(gamma), "--json"]
        for let in lets:
            command += ["--let", let]
        done = subprocess.run(command, capture_output=True, text=True, check=True)
        return json.loads(done.stdout)

    return run
