#!/usr/bin/env python3
"""Reads phase's --format vdb files back with OpenVDB's Python module (Debian's python3-openvdb).

  readback_vdb.py FILE.vdb ...        prints each file's grids: name, class, voxel size, active
                                      voxels, bounding box, mass (sum of density x voxel volume)
  readback_vdb.py --phase BIN --scene SCENE.toml --work DIR
                                      runs `phase run SCENE --format vdb` into DIR and checks
                                      every frame against states.csv: one file per row, the grid
                                      `density` a fog volume in metres, its mass the particles'
                                      (1e-5 relative) and its centre of mass theirs (1e-3 voxel)

Exits 1 on the first mismatch, naming the file and what differs.
"""
import argparse
import csv
import pathlib
import shutil
import subprocess
import sys

import pyopenvdb as vdb


def summary(path):
    """(metadata, grid, voxel size, active voxels, world bbox, mass, centre of mass)."""
    grids, meta = vdb.readAll(str(path))
    density = [g for g in grids if g.name == "density"]
    if len(density) != 1:
        raise SystemExit(f"{path}: expected one grid named density, got {[g.name for g in grids]}")
    grid = density[0]
    voxel = grid.transform.voxelSize()
    cell = voxel[0] * voxel[1] * voxel[2]
    mass = 0.0
    moment = [0.0, 0.0, 0.0]
    for item in grid.iterOnValues():
        lo, hi = item["min"], item["max"]
        count = (hi[0] - lo[0] + 1) * (hi[1] - lo[1] + 1) * (hi[2] - lo[2] + 1)
        m = item["value"] * count * cell
        mass += m
        centre = grid.transform.indexToWorld(tuple((a + b) / 2 for a, b in zip(lo, hi)))
        for d in range(3):
            moment[d] += m * centre[d]
    com = [x / mass for x in moment] if mass > 0 else None
    box = grid.evalActiveVoxelBoundingBox()
    return meta, grid, voxel, grid.activeVoxelCount(), box, mass, com


def show(paths):
    for path in paths:
        meta, grid, voxel, active, box, mass, com = summary(path)
        print(f"{path}: grid {grid.name!r} ({grid.gridClass}), voxel {voxel[0]:g} m, "
              f"{active} active voxels, index bbox {box[0]}..{box[1]}, mass {mass:.9g} kg, "
              f"centre of mass {com}, metadata {dict(meta)}")


def states(path):
    """[(t, [(x, y, z), ...])] per row of states.csv; a particle is 6 numbers."""
    rows = []
    with open(path, newline="") as f:
        reader = csv.reader(f)
        next(reader)
        for row in reader:
            numbers = [float(v) for v in row[1:] if v != ""]
            rows.append((float(row[0]), [tuple(numbers[i:i + 3]) for i in range(0, len(numbers), 6)]))
    return rows


def check(phase, scene, work, particle_mass):
    shutil.rmtree(work, ignore_errors=True)
    run = subprocess.run([phase, "run", scene, "--duration", "1.5", "--fps", "10", "--format",
                          "vdb", "--out", str(work)], capture_output=True, text=True)
    if run.returncode != 0:
        raise SystemExit(f"phase run failed ({run.returncode}): {run.stderr}")
    rows = states(work / "states.csv")
    files = sorted((work / "vdb").glob("*.vdb"))
    if len(files) != len(rows):
        raise SystemExit(f"{len(files)} vdb files for {len(rows)} rows of states.csv")
    for path, (t, points) in zip(files, rows):
        meta, grid, voxel, active, box, mass, com = summary(path)
        expected = particle_mass * len(points)
        problems = []
        if grid.gridClass != "fog volume":
            problems.append(f"class {grid.gridClass!r}, expected 'fog volume'")
        if abs(meta["time"] - t) > 1e-9:
            problems.append(f"time {meta['time']}, states.csv says {t}")
        if abs(mass - expected) > 1e-5 * expected:
            problems.append(f"mass {mass!r} kg, the {len(points)} particles have {expected!r}")
        if points:
            mean = [sum(p[d] for p in points) / len(points) for d in range(3)]
            off = max(abs(com[d] - mean[d]) for d in range(3)) / voxel[0]
            if off > 1e-3:
                problems.append(f"centre of mass {com} is {off:.3g} voxels from {mean}")
        if problems:
            raise SystemExit(f"{path}: " + "; ".join(problems))
        print(f"{path.name}: t = {t:g} s, {len(points)} particles, {active} active voxels, "
              f"mass {mass:.6g} kg")
    print(f"ok: {len(files)} frames")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("files", nargs="*", type=pathlib.Path)
    parser.add_argument("--phase")
    parser.add_argument("--scene")
    parser.add_argument("--work", type=pathlib.Path)
    parser.add_argument("--particle-mass", type=float, default=0.001,
                        help="kg per particle (smoke.toml's emitter: 0.001)")
    args = parser.parse_args()
    if args.phase:
        check(args.phase, args.scene, args.work, args.particle_mass)
    else:
        show(args.files)


if __name__ == "__main__":
    sys.exit(main())
