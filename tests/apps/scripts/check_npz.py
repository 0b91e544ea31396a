"""Reads DIR/frames.npz with numpy.load and compares it with DIR/states.csv and DIR/energy.csv.

The CSV files print each double in its shortest form that reads back to the same double, so the
two must agree exactly. Prints one line per finding; exits 1 on any difference.
"""
import sys
import zipfile

import numpy as np


def rows(path):
    with open(path) as f:
        next(f)  # the header
        return [line.rstrip("\n").split(",") for line in f]


def main(folder, expect_offsets):
    archive = f"{folder}/frames.npz"
    bad = zipfile.ZipFile(archive).testzip()  # checks every member's CRC-32
    if bad is not None:
        print(f"bad CRC in {bad}")
        return 1
    z = np.load(archive)
    names = sorted(z.files)
    want = sorted(["times", "energies", "states"] + (["offsets"] if expect_offsets else []))
    if names != want:
        print(f"members {names}, expected {want}")
        return 1
    states = rows(f"{folder}/states.csv")
    energy = np.loadtxt(f"{folder}/energy.csv", delimiter=",", skiprows=1, ndmin=2)
    times = np.array([float(r[0]) for r in states])
    problems = []
    if z["times"].dtype != np.float64 or not np.array_equal(z["times"], times):
        problems.append("times differ from states.csv")
    if z["energies"].shape != (len(states), 3) or not np.array_equal(z["energies"], energy[:, 1:]):
        problems.append("energies differ from energy.csv")
    if expect_offsets:
        offsets = z["offsets"]
        if offsets.dtype != np.int64 or offsets.shape != (len(states) + 1,) or offsets[0] != 0:
            problems.append(f"offsets: {offsets.dtype} {offsets.shape}")
        for k, r in enumerate(states):
            frame = np.array([float(v) for v in r[1:] if v != ""])
            if not np.array_equal(z["states"][offsets[k]:offsets[k + 1]], frame):
                problems.append(f"frame {k} differs")
                break
        sizes = np.diff(offsets)
        print(f"frames {len(states)}, dimension {sizes.min()} to {sizes.max()}")
    else:
        csv = np.array([[float(v) for v in r[1:]] for r in states])
        if z["states"].shape != csv.shape or not np.array_equal(z["states"], csv):
            problems.append(f"states {z['states'].shape} differ from states.csv {csv.shape}")
        print(f"frames {csv.shape[0]}, dimension {csv.shape[1]}")
    for p in problems:
        print(p)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2] == "offsets"))
