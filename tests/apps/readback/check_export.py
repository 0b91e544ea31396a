#!/usr/bin/env python3
"""Runs `phase run SCENE --format obj --format vtk` and reads the frames back as a user would:
the .vtp files with VTK's own reader, the .obj files with meshio (and their o/p/l lines, which
meshio skips, by hand), the .pvd with an XML parser. Everything is compared with the run's own
states.csv and with what the scene must give (counts, the cloth's grid).

Exit status: 0 passed, 1 failed, 77 (ctest's SKIP_RETURN_CODE) when vtk, meshio or numpy are
missing and PHASE_REQUIRE_EXPORT_READERS is not 1.
"""
import argparse
import csv
import os
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

try:
    import meshio
    import numpy as np
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy
except ImportError as missing:
    required = os.environ.get("PHASE_REQUIRE_EXPORT_READERS", "0") == "1"
    print(f"{'FAILED' if required else 'SKIPPED'}: {sys.executable} cannot import {missing.name} "
          "(Debian: python3-vtk9, python3-meshio, python3-numpy)")
    sys.exit(1 if required else 77)

# Both sides print the shortest decimal that reads back as the same double, so coordinates
# should agree exactly; the bound allows for a reader that rounds in its last bit.
RTOL = 1e-15
failures = []


def check(ok, what):
    if not ok:
        failures.append(what)
    return ok


def close(a, b, what, rtol=RTOL, atol=1e-300):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if not check(a.shape == b.shape, f"{what}: shape {a.shape} != {b.shape}"):
        return
    if a.size:
        err = np.max(np.abs(a - b) / (np.abs(b) * rtol + atol))
        check(err <= 1, f"{what}: differs by {np.max(np.abs(a - b)):.3g} (over the bound x{err:.3g})")


def read_states(path, stride):
    """The frames of states.csv: times and per-frame blocks of `stride` numbers, [x, v] of each
    particle alive (stride 6) or a point's x (stride 3, a system without particles)."""
    with open(path) as f:
        rows = list(csv.reader(f))[1:]
    times, states = [], []
    for row in rows:
        times.append(float(row[0]))
        values = [float(v) for v in row[1:] if v != ""]
        if not check(len(values) % stride == 0, f"states.csv at t={row[0]}: {len(values)} values"):
            values = values[:len(values) - len(values) % stride]
        states.append(np.array(values).reshape(-1, stride))
    return np.array(times), states


def read_vtp(path):
    reader = vtk.vtkXMLPolyDataReader()
    reader.SetFileName(str(path))
    reader.Update()
    check(reader.GetErrorCode() == 0, f"{path.name}: VTK reader error {reader.GetErrorCode()}")
    return reader.GetOutput()


def cell_array(cells):
    """A vtkCellArray as a list of index tuples."""
    out, ids = [], vtk.vtkIdList()
    cells.InitTraversal()
    while cells.GetNextCell(ids):
        out.append(tuple(ids.GetId(k) for k in range(ids.GetNumberOfIds())))
    return out


def point_array(poly, name):
    a = poly.GetPointData().GetArray(name)
    return None if a is None else vtk_to_numpy(a).astype(float)


def area_weighted_normals(points, triangles):
    """The reference: per point, the normalised sum of (b - a) x (c - a) over its triangles."""
    sums = np.zeros_like(points)
    for a, b, c in triangles:
        n = np.cross(points[b] - points[a], points[c] - points[a])
        sums[[a, b, c]] += n
    lengths = np.linalg.norm(sums, axis=1)
    return sums / np.where(lengths > 0, lengths, 1)[:, None]


def consistently_wound(triangles):
    """Every edge of an orientable, consistently wound mesh is crossed once each way at most."""
    directed = {}
    for tri in triangles:
        for k in range(3):
            edge = (tri[k], tri[(k + 1) % 3])
            directed[edge] = directed.get(edge, 0) + 1
    return all(n == 1 for n in directed.values())


def read_obj_elements(path):
    """What meshio skips: the objects, with their faces (as v/vt/vn triples), points and lines."""
    objects, current = {}, None
    for line in open(path):
        words = line.split()
        if not words or words[0].startswith("#"):
            continue
        if words[0] == "o":
            current = objects.setdefault(words[1], {"f": [], "p": [], "l": []})
        elif words[0] in ("f", "p", "l"):
            check(current is not None, f"{path.name}: '{words[0]}' before any 'o'")
            if words[0] == "f":
                current["f"].append([tuple(int(i) for i in w.split("/")) for w in words[1:]])
            else:
                current[words[0]].append([int(w) for w in words[1:]])
    return objects


def check_with_vtk_filters(name, poly, args):
    """VTK's own view of the cloth: its boundary is the grid's rim and no edge has more than two
    triangles (vtkFeatureEdges); its normals (vtkPolyDataNormals, from the same winding but
    averaged without area weights) point the same way as ours."""
    cols, rows = args.grid
    edges = vtk.vtkFeatureEdges()
    edges.SetInputData(poly)
    edges.FeatureEdgesOff()
    edges.ManifoldEdgesOff()
    edges.NonManifoldEdgesOff()
    edges.BoundaryEdgesOn()
    edges.Update()
    boundary = edges.GetOutput().GetNumberOfLines()
    check(boundary == 2 * (cols - 1 + rows - 1), f"{name}: {boundary} boundary edges")
    edges.BoundaryEdgesOff()
    edges.NonManifoldEdgesOn()
    edges.Update()
    check(edges.GetOutput().GetNumberOfLines() == 0, f"{name}: non-manifold edges")
    normals = vtk.vtkPolyDataNormals()
    normals.SetInputData(poly)
    normals.ConsistencyOff()  # keep the file's winding
    normals.AutoOrientNormalsOff()
    normals.SplittingOff()
    normals.Update()
    theirs = vtk_to_numpy(normals.GetOutput().GetPointData().GetNormals())
    dots = np.sum(theirs * point_array(poly, "Normals"), axis=1)[:args.cloth_points]
    # The weights differ, so the directions differ a little at folds (0.85 at worst in the
    # shipped scenes); a flipped normal would give -1.
    check(np.all(dots > 0.5), f"{name}: a normal against vtkPolyDataNormals: dot {dots.min():.3g}")


def check_cloth_frame(name, points, triangles, normals, uvs, args, t, first):
    close(normals[:args.cloth_points], area_weighted_normals(points, triangles)[:args.cloth_points],
          f"{name}: normals against the area-weighted sum", rtol=1e-9, atol=1e-12)
    lengths = np.linalg.norm(normals[:args.cloth_points], axis=1)
    check(np.all(np.abs(lengths - 1) < 1e-12), f"{name}: normals not unit ({lengths.min()}..{lengths.max()})")
    check(consistently_wound(triangles), f"{name}: triangles not wound consistently")
    if first:  # the flat cloth at the start: every normal is the plane's
        close(normals[:args.cloth_points], np.tile(args.flat_normal, (args.cloth_points, 1)),
              f"{name}: normals of the flat cloth", rtol=0, atol=1e-12)
    cols, rows = args.grid
    k = np.arange(cols * rows)
    grid = np.stack([(k % cols) / (cols - 1), (k // cols) / (rows - 1)], axis=1)
    check(np.all((uvs >= 0) & (uvs <= 1)), f"{name}: uv outside [0, 1]")
    close(uvs[:cols * rows], grid, f"{name}: uv against the grid (column, row)", rtol=0, atol=1e-15)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("phase")
    parser.add_argument("scene", help="a scene file or a built-in system")
    parser.add_argument("work")
    parser.add_argument("--run", nargs="*", default=[], help="more `phase run` arguments")
    parser.add_argument("--triangles", type=int, default=0)
    parser.add_argument("--lines", type=int, default=0)
    parser.add_argument("--free", default="all", help="free points per frame: a number or 'all'")
    parser.add_argument("--grid", type=int, nargs=2, help="the cloth's columns and rows")
    parser.add_argument("--cloth-name", default="cloth")
    parser.add_argument("--flat-normal", type=float, nargs=3)
    parser.add_argument("--lifetime", type=float, help="emitted particles: their lifetime")
    parser.add_argument("--circle", action="store_true",
                        help="the built-in circle: a point per 3 numbers, velocity (-y, x, 0)")
    args = parser.parse_args()
    args.run = [a for r in args.run for a in r.split()]  # "--duration 0.2" as one argument too
    args.cloth_points = args.grid[0] * args.grid[1] if args.grid else 0

    out = Path(args.work)
    subprocess.run(["rm", "-rf", str(out)], check=True)
    run = subprocess.run([args.phase, "run", args.scene, "--format", "obj", "--format", "vtk",
                          "--out", str(out)] + args.run, capture_output=True, text=True)
    if run.returncode != 0:
        print(run.stdout, run.stderr)
        return 1
    times, states = read_states(out / "states.csv", 3 if args.circle else 6)
    counts = [len(s) for s in states]

    # The collection ParaView opens: a DataSet per row of states.csv, at its time.
    pvds = list((out / "vtk").glob("*.pvd"))
    check(len(pvds) == 1, f"vtk/: {len(pvds)} .pvd files")
    datasets = ET.parse(pvds[0]).getroot().find("Collection").findall("DataSet")
    check(len(datasets) == len(times), f"pvd: {len(datasets)} data sets, states.csv {len(times)} rows")
    close([float(d.get("timestep")) for d in datasets], times, "pvd timesteps")
    objs = sorted((out / "obj").glob("*.obj"))
    check(len(objs) == len(times), f"obj/: {len(objs)} files, states.csv {len(times)} rows")

    ages_seen = False
    for k, (dataset, obj, state, t) in enumerate(zip(datasets, objs, states, times)):
        n = len(state)
        free = n if args.free == "all" else int(args.free)
        vtp = out / "vtk" / dataset.get("file")
        poly = read_vtp(vtp)
        name = vtp.name
        check(poly.GetNumberOfPoints() == n, f"{name}: {poly.GetNumberOfPoints()} points, csv {n}")
        check(poly.GetNumberOfVerts() == free, f"{name}: {poly.GetNumberOfVerts()} verts, want {free}")
        check(poly.GetNumberOfLines() == args.lines, f"{name}: {poly.GetNumberOfLines()} lines")
        check(poly.GetNumberOfPolys() == args.triangles, f"{name}: {poly.GetNumberOfPolys()} polys")
        if n:
            points = vtk_to_numpy(poly.GetPoints().GetData()).astype(float)
            close(points, state[:, :3], f"{name}: points against states.csv")
            velocity = point_array(poly, "velocity")
            if args.circle:  # f(x, y, z) = (-y, x, 0), and no masses
                close(velocity, np.stack([-state[:, 1], state[:, 0], 0 * state[:, 2]], axis=1),
                      f"{name}: velocity against f(X) = (-y, x, 0)")
                check(point_array(poly, "mass") is None, f"{name}: a mass without particles")
            else:
                close(velocity, state[:, 3:], f"{name}: velocity against states.csv")
                check(point_array(poly, "mass") is not None, f"{name}: no mass")
                pinned = point_array(poly, "pinned")
                check(pinned is not None and set(np.unique(pinned)) <= {0, 1},
                      f"{name}: pinned not 0/1")
            verts = [c[0] for c in cell_array(poly.GetVerts())]
            triangles = cell_array(poly.GetPolys())
            check(all(len(c) == 3 for c in triangles), f"{name}: a poly is not a triangle")
            in_triangle = {i for c in triangles for i in c}
            check(sorted(verts) == [i for i in range(n) if i not in in_triangle],
                  f"{name}: verts are not exactly the points outside triangles")
        age = point_array(poly, "age")
        if not args.circle:  # every frame has the particle arrays, empty or not
            check(point_array(poly, "mass") is not None, f"{name}: no mass")
            check(point_array(poly, "pinned") is not None, f"{name}: no pinned")
        if args.lifetime is not None:
            check(age is not None, f"{name}: no age")
        if args.lifetime is not None and n:
            ages_seen = True
            if age is not None:
                check(np.all((age >= 0) & (age <= min(t, args.lifetime) + 1e-9)),
                      f"{name}: age outside [0, min(t, lifetime)]: {age.min()}..{age.max()}")
                # Particles are appended at birth and removed in order: the oldest come first.
                check(np.all(np.diff(age) <= 1e-12), f"{name}: ages not oldest first")
        elif args.lifetime is None:
            check(age is None, f"{name}: an age array, but nothing was emitted")
        if args.grid:
            check_with_vtk_filters(name, poly, args)
            check_cloth_frame(name, points, np.array(triangles), point_array(poly, "Normals"),
                              point_array(poly, "uv"), args, t, k == 0)

        # The OBJ: meshio reads the vertices and the triangle mesh with its vt and vn.
        mesh = meshio.read(obj)
        name = obj.name
        check(len(mesh.points) == n, f"{name}: meshio reads {len(mesh.points)} points, csv {n}")
        if n:
            close(mesh.points, state[:, :3], f"{name}: meshio's points against states.csv")
        tris = [c.data for c in mesh.cells if c.type == "triangle"]
        tris = np.concatenate(tris) if tris else np.zeros((0, 3), int)
        check(len(tris) == args.triangles, f"{name}: meshio reads {len(tris)} triangles")
        check(all(c.type == "triangle" for c in mesh.cells), f"{name}: cells other than triangles")
        elements = read_obj_elements(obj)
        if args.grid:
            check(args.cloth_name in elements, f"{name}: no object '{args.cloth_name}'")
            faces = elements.get(args.cloth_name, {"f": []})["f"]
            check(len(faces) == args.triangles, f"{name}: object {args.cloth_name} has {len(faces)} faces")
            check(all(len(set(c)) == 1 for f in faces for c in f), f"{name}: a face's v/vt/vn differ")
            close(mesh.point_data["obj:vn"], point_array(poly, "Normals"), f"{name}: vn against the vtp's Normals")
            check_cloth_frame(name, mesh.points, tris, mesh.point_data["obj:vn"],
                              mesh.point_data["obj:vt"], args, t, k == 0)
        else:
            check("obj:vt" not in mesh.point_data, f"{name}: vt without a cloth")
        listed = [i for p in elements.get("particles", {"p": []})["p"] for i in p]
        check(sorted(listed) == sorted(c + 1 for c in verts) if n else listed == [],
              f"{name}: the 'particles' object's p lines are not the vtp's verts")
        lines = elements.get("springs", {"l": []})["l"]
        check(len(lines) == args.lines, f"{name}: {len(lines)} l lines, want {args.lines}")

    if args.lifetime is not None:
        check(ages_seen, "no frame had emitted particles")
        check(len(set(counts)) > 1, f"the particle count never changed: {counts[0]}")
    for f in failures[:20]:
        print("FAIL:", f)
    print(f"{args.scene}: {len(times)} frames, {min(counts)}..{max(counts)} particles, "
          f"{len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
