#!/usr/bin/env python3
"""`phase run` under mpirun -np 2 against the one-rank run of the same scene: states.csv and
energy.csv agree to 1e-12 (the explicit fixed-step scenes bit for bit: f of each particle is
the same sum in the same order on its rank; baraff_witkin to rounding, as CG's sums add up per
rank), the summary says how many ranks and threads ran, emitted
particles migrated, and --format vtk reads back with VTK's XMLPPolyDataReader as one data set
per frame holding every particle of that frame's states.csv row once, at its position, by id,
the ghost points that the pieces' triangles reach, and the one-rank run's triangles, lines and
vertices.

Usage: check_distributed_run.py PHASE WORKDIR MPIRUN...  (exit 0 passed, 1 failed)
"""
import csv
import os
import re
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

TOLERANCE = 1e-12
failures = []


def check(ok, what):
    if not ok:
        failures.append(what)
    return ok


def run(command):
    done = subprocess.run(command, capture_output=True, text=True, timeout=120)
    if done.returncode != 0:
        print(" ".join(command), "\n", done.stdout, done.stderr)
        sys.exit(1)
    return done.stdout


def rows(path):
    with open(path) as f:
        return list(csv.reader(f))


def compare_csv(one, two, name):
    a, b = rows(one), rows(two)
    if not check(a[0] == b[0] and len(a) == len(b), f"{name}: header or row count differ"):
        return
    worst, identical = 0.0, True
    for ra, rb in zip(a[1:], b[1:]):
        if not check(len(ra) == len(rb), f"{name}: row lengths differ at t = {ra[0]}"):
            return
        for x, y in zip(ra, rb):
            if x == y:
                continue
            identical = False
            if not check(x != "" and y != "", f"{name}: a field is empty on one side only"):
                return
            worst = max(worst, abs(float(x) - float(y)))
    check(worst <= TOLERANCE, f"{name}: largest difference {worst:.3g} > {TOLERANCE}")
    print(f"  {name}: {len(a) - 1} rows, {'bit-identical' if identical else f'max |diff| {worst:.3g}'}")


def cells_by_id(data, ids, kind):
    """The cells of one kind (Polys, Lines, Verts) as sorted tuples of global particle ids."""
    import vtk
    array = {"Polys": data.GetPolys, "Lines": data.GetLines, "Verts": data.GetVerts}[kind]()
    array.InitTraversal()
    cell, out = vtk.vtkIdList(), []
    while array.GetNextCell(cell):
        out.append(tuple(sorted(int(ids[cell.GetId(k)]) for k in range(cell.GetNumberOfIds()))))
    return sorted(out)


def check_vtk(out, states, single):
    """The pieces read back as one data set per frame: the owned points (vtkGhostType 0) are
    states.csv's particles, each once; the ghosts copy owned points; and the triangles, lines
    and vertices, by global id, are those of the one-rank run's frame (`single`)."""
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy

    pvds = list((out / "vtk").glob("*.pvd"))
    if not check(len(pvds) == 1, f"{out}/vtk: {len(pvds)} .pvd files"):
        return
    datasets = ET.parse(pvds[0]).getroot().find("Collection").findall("DataSet")
    singles = ET.parse(next((single / "vtk").glob("*.pvd"))).getroot().find("Collection")
    singles = singles.findall("DataSet")
    table = rows(states)[1:]
    check(len(datasets) == len(table) == len(singles),
          f"pvd: {len(datasets)} data sets, {len(table)} frames, one rank {len(singles)}")
    ghosts = polys = 0
    for d, s, row in zip(datasets, singles, table):
        check(abs(float(d.get("timestep")) - float(row[0])) <= 1e-12, "pvd timestep")
        values = [float(v) for v in row[1:] if v != ""]
        reader = vtk.vtkXMLPPolyDataReader()
        reader.SetFileName(str(pvds[0].parent / d.get("file")))
        reader.Update()
        data = reader.GetOutput()
        n = len(values) // 6
        if data.GetNumberOfPoints() == 0:
            check(n == 0, f"t = {row[0]}: no points, states.csv has {n}")
            continue
        points = vtk_to_numpy(data.GetPoints().GetData())
        ids = vtk_to_numpy(data.GetPointData().GetArray("id"))
        ghost = vtk_to_numpy(data.GetPointData().GetArray("vtkGhostType"))
        owned = [k for k in range(len(ids)) if ghost[k] == 0]
        if not check(len(owned) == n, f"t = {row[0]}: {len(owned)} owned points, states.csv has {n}"):
            continue
        check(len({int(ids[k]) for k in owned}) == n, "duplicate ids among the owned points")
        # The ids rank the particles: the k-th smallest is column block k of states.csv.
        order = sorted(owned, key=lambda k: ids[k])
        rank_of = {int(ids[k]): j for j, k in enumerate(order)}
        worst = max(abs(points[k][c] - values[6 * rank_of[int(ids[k])] + c])
                    for k in range(len(ids)) for c in range(3))
        check(worst == 0.0, f"t = {row[0]}: points (ghosts too) differ from states.csv by {worst}")
        ghosts += len(ids) - n
        one = vtk.vtkXMLPolyDataReader()
        one.SetFileName(str(single / "vtk" / s.get("file")))
        one.Update()
        whole = one.GetOutput()
        # The one-rank run numbers its points in states.csv's order, the ranks of the ids.
        by_rank = sorted(rank_of, key=rank_of.get)
        for kind in ("Polys", "Lines", "Verts"):
            mine = cells_by_id(data, ids, kind)
            theirs = cells_by_id(whole, by_rank, kind)
            check(mine == theirs, f"t = {row[0]}: {kind}: {len(mine)} cells, one rank {len(theirs)}")
        polys += data.GetNumberOfPolys()
    print(f"  vtk: {len(datasets)} frames read back as one data set each, "
          f"{polys} triangles, {ghosts} ghost points in all")


def have_vtk():
    """VTK's Python module (Debian: python3-vtk9); without it the read-back is skipped, or
    fails where PHASE_REQUIRE_EXPORT_READERS=1 (CI), like the other export read-back tests."""
    try:
        import vtk  # noqa: F401
        return True
    except ImportError:
        required = os.environ.get("PHASE_REQUIRE_EXPORT_READERS", "0") == "1"
        check(not required, f"{sys.executable} cannot import vtk (Debian: python3-vtk9)")
        print("  vtk: SKIPPED (no vtk module)")
        return False


def main():
    phase, work, mpirun = sys.argv[1], Path(sys.argv[2]), sys.argv[3:]
    scenes = Path(__file__).resolve().parents[2] / "scenes"
    cases = [
        # births, migration across the cut and expiry (lifetime 3 s)
        ("smoke", [str(scenes / "smoke.toml"), "--duration", "3.2", "--fps", "10"], True),
        # springs across the cut (ghosts), colliders, the strain limit; an adaptive method
        # (which scenes with colliders run at their fixed step)
        ("cloth", [str(scenes / "cloth-on-sphere.toml"), "--duration", "0.3",
                   "--integrator", "dopri5"], True),
        # self-collision (on rank 0's whole cloth), rk4 at a quarter of the scene's step
        ("fold", [str(scenes / "cloth-fold.toml"), "--duration", "1.1", "--integrator", "rk4",
                  "--dt", str(1 / 480)], False),
        # baraff_witkin, the coupling to the ghosts exchanged at every product, contacts with
        # the ball in the solve from 0.23 s; block_diagonal, which the split leaves as it is:
        # equal to rounding (CG's sums add up per rank)
        ("cloth-implicit", [str(scenes / "cloth-on-sphere.toml"), "--duration", "0.3",
                            "--integrator", "baraff_witkin", "--dt", str(1 / 60), "--option",
                            "preconditioner=block_diagonal"], True),
        # truly adaptive: step sizes from the error norms summed over the ranks
        ("chain", [str(scenes / "pendulum-chain.toml"), "--duration", "0.5",
                   "--integrator", "dopri5"], False),
    ]
    shutil.rmtree(work, ignore_errors=True)
    for name, args, vtk in cases:
        print(name)
        one, two = work / f"{name}-1", work / f"{name}-2"
        fmt = ["--format", "vtk"] if vtk else []
        run([phase, "run", *args, *fmt, "--threads", "1", "--out", str(one)])
        summary = run([*mpirun, phase, "run", *args, *fmt, "--threads", "1", "--out", str(two)])
        check("2 ranks, 1 thread each" in summary, f"{name}: summary: {summary.splitlines()[0]}")
        if name == "smoke":
            migrated = re.findall(r"migrated between ranks (\d+)", summary)
            check(migrated and int(migrated[0]) > 0, f"smoke: no particle migrated: {migrated}")
        if name == "cloth":
            check("ghost particles" in summary and " 0 ghost" not in summary,
                  f"cloth: no ghosts: {summary}")
        if name == "cloth-implicit":
            check("linear-solver iterations" in summary and "held in the solve" in summary,
                  f"cloth-implicit: no solver work or contacts in the summary: {summary}")
        if name == "fold":
            line = [l for l in summary.splitlines() if "self-collision (on rank 0):" in l]
            check(line and int(line[0].split(":")[1].split()[0]) > 0,
                  f"fold: no self-collision impulses: {line}")
        compare_csv(one / "states.csv", two / "states.csv", f"{name} states.csv")
        compare_csv(one / "energy.csv", two / "energy.csv", f"{name} energy.csv")
        if vtk and have_vtk():
            check_vtk(two, two / "states.csv", one)
    # A method that needs more than f is refused by name, before anything is written.
    refused = subprocess.run([*mpirun, phase, "run", str(scenes / "cloth-on-sphere.toml"),
                              "--integrator", "bdf", "--out", str(work / "refused")],
                             capture_output=True, text=True, timeout=120)
    check(refused.returncode != 0 and (refused.stderr + refused.stdout).count(
          "does not run on a state split among ranks") == 1,
          f"bdf under mpirun: {refused.returncode} {refused.stderr}")
    check(not (work / "refused" / "states.csv").exists(), "bdf under mpirun wrote states.csv")
    # The same failure on every rank is said once (by rank 0), and nothing is written: rk4 at
    # cloth-fold's own step runs away.
    diverged = subprocess.run([*mpirun, phase, "run", str(scenes / "cloth-fold.toml"),
                               "--integrator", "rk4", "--out", str(work / "diverged")],
                              capture_output=True, text=True, timeout=120)
    said = (diverged.stderr + diverged.stdout).count("phase: error: diverged at t = ")
    check(diverged.returncode != 0 and said == 1,
          f"rk4 on cloth-fold under mpirun: exit {diverged.returncode}, said {said} times: "
          f"{diverged.stderr}")
    check("rest lengths relative to each other" in diverged.stderr,
          f"rk4 on cloth-fold under mpirun: {diverged.stderr}")
    check(not (work / "diverged" / "states.csv").exists(), "a diverged run wrote states.csv")
    for f in failures:
        print("FAILED:", f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
