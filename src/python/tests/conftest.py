"""Shared helpers of the Python module's tests: where the sources and the command line are.

ctest sets BIPEDSIM_SOURCE_DIR and BIPEDSIM_EXECUTABLE (src/python/CMakeLists.txt); the tests
compare the module with the CLI, which runs the same library code.
"""
import csv
import json
import os
import pathlib
import subprocess

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("BIPEDSIM_SOURCE_DIR",
                                         pathlib.Path(__file__).resolve().parents[3]))
EXAMPLES = SOURCE_DIR / "examples"
PAPER_BIPED = EXAMPLES / "models" / "paper_biped.yaml"
PAPER_STAND = EXAMPLES / "scenarios" / "paper_stand.yaml"


def cli(*args, expect=0):
    """Runs `bipedsim ARGS`; returns its stdout, after checking its exit code."""
    exe = os.environ.get("BIPEDSIM_EXECUTABLE")
    if not exe:
        pytest.skip("BIPEDSIM_EXECUTABLE is not set (ctest sets it)")
    done = subprocess.run([exe, *map(str, args)], capture_output=True, text=True, check=False)
    assert done.returncode == expect, done.stdout + done.stderr
    return done.stdout


def cli_json(*args):
    return json.loads(cli(*args))


def read_log_csv(path):
    """log.csv as (header, rows of floats); float() reads the shortest round-trip text exactly."""
    with open(path, newline="") as f:
        reader = csv.reader(f)
        header = next(reader)
        rows = [[float(cell) for cell in row] for row in reader]
    return header, rows
