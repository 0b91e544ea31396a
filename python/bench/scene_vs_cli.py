"""A scene through Python (phase.load_scene(path).run(...)) against the same scene through the
command line (`phase run`): wall time of each (best of several, interleaved), their ratio (the
issue's goal: within 5 %), and the largest difference between the last frames (the same
computation gives the same numbers).

The command line's time is the whole process: start, reading the scene, the run, and writing
states.csv and energy.csv; Python's is scene loading and run() returning the frames as arrays.

    PYTHONPATH=build/release/python /usr/bin/python3 python/bench/scene_vs_cli.py \
        [--cli build/release/apps/phase/phase]
"""
import argparse
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

import phase

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
# scene file, duration (s): about a second each on the build machine.
SCENES = [
    ("pendulum-chain.toml", 200.0),  # 5 particles, rk4, 400 000 steps, nothing between steps
    ("flag.toml", 2.0),  # cloth with a strain limit: acts between steps
    ("cloth-on-sphere.toml", 2.0),  # cloth and a sphere collider
]


def last_csv_row(path):
    with open(path, "rb") as f:
        f.seek(0, os.SEEK_END)
        size = f.tell()
        f.seek(max(0, size - (1 << 20)))
        lines = f.read().decode().strip().splitlines()
    return np.array([float(v) for v in lines[-1].split(",")])


def run_cli(cli, scene, duration, out):
    start = time.perf_counter()
    subprocess.run([cli, "run", scene, "-q", "--duration", str(duration), "--out", out],
                   check=True, stdout=subprocess.DEVNULL)
    return time.perf_counter() - start


def run_python(scene, duration):
    start = time.perf_counter()
    r = phase.load_scene(scene).run(duration=duration)
    return time.perf_counter() - start, r


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--cli", default=os.path.join(ROOT, "build", "release", "apps", "phase",
                                                      "phase"))
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    if not os.access(args.cli, os.X_OK):
        sys.exit(f"no command line at {args.cli}: build the phase_cli target or give --cli")
    print("| scene | duration s | steps | CLI wall s | CLI at duration 0 s | Python wall s | "
          "Python / CLI | Python / (CLI - CLI at 0) | last frame: largest difference |")
    print("|---|---|---|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as out:
        out = os.path.join(out, "run")
        for name, duration in SCENES:
            scene = os.path.join(ROOT, "scenes", name)
            cli_best, cli_zero, py_best, r = np.inf, np.inf, np.inf, None
            for _ in range(args.repeats):  # interleaved: load changes hit both sides
                # The process's start, reading the scene and writing one frame.
                cli_zero = min(cli_zero, run_cli(args.cli, scene, 0, out))
                cli_best = min(cli_best, run_cli(args.cli, scene, duration, out))
                wall, r = run_python(scene, duration)
                py_best = min(py_best, wall)
            row = last_csv_row(os.path.join(out, "states.csv"))
            diff = np.abs(row[1:] - r["states"][-1]).max()
            print(f"| {name} | {duration:g} | {r['steps']} | {cli_best:.3f} | {cli_zero:.3f} | "
                  f"{py_best:.3f} | {py_best / cli_best:.3f} | "
                  f"{py_best / (cli_best - cli_zero):.3f} | {diff:.1e} |")
            sys.stdout.flush()


if __name__ == "__main__":
    main()
