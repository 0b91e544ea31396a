"""phase.solve_ivp against scipy.integrate.solve_ivp, same Python right-hand side (issue 14's
benchmark): Arenstorf and Pleiades (SciPy's RK45, DOP853 against phase's dopri5, tsit5, dop853,
vern7, vern9), Robertson and the Oregonator (Radau, BDF, LSODA against phase's radau5, bdf, auto,
rodas5p), rtol 1e-4 ... 1e-10.

For each run: wall time (best of a few repeats), f evaluations, the achieved error at the end
against a tight reference, wall / (nfev x cost of one Python call of f) (the floor is 1), phase's time over
the same number of calls of f alone, timed alternately with the runs (the same load), and
each side's best method at equal achieved error (work-precision curves interpolated in
log-log, at the decades both sides reach). Wall and CPU time: the machine may be shared, and
CPU time is less disturbed by other processes. No Jacobian is given: both sides difference f.

    PYTHONPATH=build/release/python /usr/bin/python3 python/bench/vs_scipy.py [--quick]

It prints Markdown tables (docs/python.md holds a run of them).
"""
import argparse
import sys
import time

import numpy as np
import scipy
import scipy.integrate

import phase

# ---------------------------------------------------------------------------------------------
# Problems (Hairer, Nørsett & Wanner I and II)

MU = 0.012277471
MU2 = 1 - MU


def arenstorf(t, y):
    y1, y2, v1, v2 = y
    d1 = ((y1 + MU) ** 2 + y2 ** 2) ** 1.5
    d2 = ((y1 - MU2) ** 2 + y2 ** 2) ** 1.5
    return np.array([v1, v2,
                     y1 + 2 * v2 - MU2 * (y1 + MU) / d1 - MU * (y1 - MU2) / d2,
                     y2 - 2 * v1 - MU2 * y2 / d1 - MU * y2 / d2])


PLEIADES_M = np.arange(1.0, 8.0)


def pleiades(t, u):
    x, y = u[0:7], u[7:14]
    dx = x[None, :] - x[:, None]
    dy = y[None, :] - y[:, None]
    r3 = (dx * dx + dy * dy) ** 1.5
    np.fill_diagonal(r3, np.inf)
    return np.concatenate([u[14:28], (PLEIADES_M * dx / r3).sum(axis=1),
                           (PLEIADES_M * dy / r3).sum(axis=1)])


def robertson(t, y):
    y1, y2, y3 = y
    return np.array([-0.04 * y1 + 1e4 * y2 * y3,
                     0.04 * y1 - 1e4 * y2 * y3 - 3e7 * y2 * y2,
                     3e7 * y2 * y2])


def oregonator(t, y):
    y1, y2, y3 = y
    return np.array([77.27 * (y2 + y1 * (1 - 8.375e-6 * y1 - y2)),
                     (y3 - (1 + y1) * y2) / 77.27,
                     0.161 * (y1 - y3)])


PROBLEMS = {
    # name: (f, t_span, y0, atol = rtol * this, error measure, kind)
    "arenstorf": (arenstorf, (0.0, 17.0652165601579625588917206249),
                  np.array([0.994, 0.0, 0.0, -2.00158510637908252240537862224]), 1.0, "abs",
                  "explicit"),
    "pleiades": (pleiades, (0.0, 3.0),
                 np.array([3, 3, -1, -3, 2, -2, 2, 3, -3, 2, 0, 0, -4, 4,
                           0, 0, 0, 0, 0, 1.75, -1.5, 0, 0, 0, -1.25, 1, 0, 0], dtype=float),
                 1.0, "abs", "explicit"),
    "robertson": (robertson, (0.0, 1e5), np.array([1.0, 0.0, 0.0]), 1e-6, "rel", "stiff"),
    "oregonator": (oregonator, (0.0, 360.0), np.array([1.0, 2.0, 3.0]), 1.0, "rel", "stiff"),
}
# Each side's methods for a kind of problem: SciPy's own, and phase's (the ones SciPy's names
# map to, and phase's other methods of that kind: the goal compares each side's best).
METHODS = {
    "explicit": {"scipy": ["RK45", "DOP853"],
                 "phase": ["dopri5", "tsit5", "dop853", "vern7", "vern9"]},
    "stiff": {"scipy": ["Radau", "BDF", "LSODA"], "phase": ["radau5", "bdf", "auto", "rodas5p"]},
}


def interleaved(kind):
    """(who, method) pairs, phase's and SciPy's alternating, so that load changes hit both."""
    phase_side = [("phase", m) for m in METHODS[kind]["phase"]]
    scipy_side = [("scipy", m) for m in METHODS[kind]["scipy"]]
    pairs = []
    for k in range(max(len(phase_side), len(scipy_side))):
        pairs += phase_side[k:k + 1] + scipy_side[k:k + 1]
    return pairs


def error(y, ref, measure):
    if measure == "abs":
        return float(np.abs(y - ref).max())
    return float((np.abs(y - ref) / np.abs(ref)).max())


def f_cost(f, y0):
    """The cost of one Python call of f alone (best of several batches: the machine is shared)."""
    best = np.inf
    for _ in range(7):
        n = 2000
        start = time.perf_counter()
        for _ in range(n):
            f(0.0, y0)
        best = min(best, (time.perf_counter() - start) / n)
    return best


def timed(fn, budget):
    """Best wall and CPU time of 3 to 25 runs: more while they take less than `budget` seconds
    in all (the machine is shared; the best run is the one least disturbed)."""
    wall, cpu, out, spent, runs = np.inf, np.inf, None, 0.0, 0
    while runs < 3 or (spent < budget and runs < 25):
        start, start_cpu = time.perf_counter(), time.process_time()
        out = fn()
        w, c = time.perf_counter() - start, time.process_time() - start_cpu
        wall, cpu, spent, runs = min(wall, w), min(cpu, c), spent + w, runs + 1
        if w > budget:
            break
    return wall, cpu, out


def timed_with_f_alone(fn, f, y0, budget):
    """As timed(fn), alternating each run with as many calls of f alone as the run made (the
    floor), so that both see the same load; the best of each."""
    wall, cpu, f_wall, f_cpu, out, spent, runs = np.inf, np.inf, np.inf, np.inf, None, 0.0, 0
    while runs < 5 or (spent < budget and runs < 25):
        start, start_cpu = time.perf_counter(), time.process_time()
        out = fn()
        w, c = time.perf_counter() - start, time.process_time() - start_cpu
        wall, cpu = min(wall, w), min(cpu, c)
        start, start_cpu = time.perf_counter(), time.process_time()
        for _ in range(out.nfev):
            f(0.0, y0)
        f_wall = min(f_wall, time.perf_counter() - start)
        f_cpu = min(f_cpu, time.process_time() - start_cpu)
        spent, runs = spent + 2 * w, runs + 1
        if w > budget:
            break
    return wall, cpu, out, f_wall, f_cpu


def reference(f, t_span, y0, kind):
    method = "vern9" if kind == "explicit" else "radau5"
    r = phase.solve_ivp(f, t_span, y0, method=method, rtol=1e-13, atol=1e-13 * 1e-6)
    assert r.success, r.message
    return r.y[:, -1]


def scipy_check(f, t_span, y0, kind):
    """An independent tight solution (SciPy's), to bound the reference's own error."""
    method = "DOP853" if kind == "explicit" else "Radau"
    r = scipy.integrate.solve_ivp(f, t_span, y0, method=method, rtol=1e-12, atol=1e-18)
    return r.y[:, -1]


def interpolate(curve, e):
    """Wall time at error e on one method's (errors, times) points, or None outside them."""
    errs, walls = (np.asarray(v, dtype=float) for v in curve)
    if len(errs) < 2 or e < errs.min() or e > errs.max():
        return None
    order = np.argsort(errs)
    return float(np.exp(np.interp(np.log(e), np.log(errs[order]), np.log(walls[order]))))


def best_at(rows, who, methods, e, key):
    best = None
    for m in methods:
        pts = [(r["err"], r[key]) for r in rows if r["who"] == who and r["method"] == m and r["ok"]]
        w = interpolate(list(zip(*pts)), e) if pts else None
        if w is not None and (best is None or w < best[0]):
            best = (w, m)
    return best


def run_problem(name, rtols, budget):
    f, t_span, y0, atol_scale, measure, kind = PROBLEMS[name]
    ref = reference(f, t_span, y0, kind)
    check = error(scipy_check(f, t_span, y0, kind), ref, measure)
    cost = f_cost(f, y0)
    rows = []
    for rtol in rtols:
        cost = min(cost, f_cost(f, y0))  # the least disturbed measurement of the whole problem
        atol = rtol * atol_scale
        for who, method in interleaved(kind):
            solve = phase.solve_ivp if who == "phase" else scipy.integrate.solve_ivp
            run = lambda: solve(f, t_span, y0, method=method, rtol=rtol, atol=atol)
            if who == "phase":
                wall, cpu, r, f_wall, f_cpu = timed_with_f_alone(run, f, y0, budget)
            else:
                wall, cpu, r = timed(run, budget)
            row = dict(problem=name, who=who, method=method, rtol=rtol, wall=wall, cpu=cpu,
                       nfev=int(r.nfev), ok=bool(r.success),
                       err=error(r.y[:, -1], ref, measure))
            if who == "phase":
                row["f_wall"], row["f_cpu"] = f_wall, f_cpu
            rows.append(row)
    for row in rows:
        row["floor"] = row["wall"] / (row["nfev"] * cost)
        if row["who"] == "phase":
            row["floor_wall"] = row["wall"] / row["f_wall"]
            row["floor_cpu"] = row["cpu"] / row["f_cpu"]
    # Equal achieved error: each side's best method at each decade both sides reach.
    phase_methods = METHODS[kind]["phase"]
    scipy_methods = METHODS[kind]["scipy"]
    equal = []
    errs = [r["err"] for r in rows if r["ok"] and r["err"] > 0]
    for k in range(int(np.floor(np.log10(min(errs)))), int(np.ceil(np.log10(max(errs)))) + 1):
        e = 10.0 ** k
        entry = dict(err=e)
        for key in ("wall", "cpu"):
            ph = best_at(rows, "phase", phase_methods, e, key)
            sc = best_at(rows, "scipy", scipy_methods, e, key)
            entry[key] = (ph, sc)
        if entry["wall"][0] and entry["wall"][1] and entry["cpu"][0] and entry["cpu"][1]:
            equal.append(entry)
    return dict(name=name, cost=cost, check=check, rows=rows, measure=measure, equal=equal)


def print_problem(p):
    print(f"\n### {p['name']}: one Python call of f {p['cost'] * 1e6:.2f} us (best); reference "
          f"against SciPy's own tight run: {p['check']:.1e}; error {p['measure']}\n")
    print("| method | rtol | wall ms | CPU ms | nfev | wall / (nfev x f) | "
          "wall / f alone | CPU / f alone | error |")
    print("|---|---|---|---|---|---|---|---|---|")
    for r in p["rows"]:
        flag = "" if r["ok"] else " (failed)"
        alone = (f"{r['floor_wall']:.2f} | {r['floor_cpu']:.2f}" if r["who"] == "phase"
                 else " | ")
        print(f"| {r['who']} {r['method']}{flag} | {r['rtol']:.0e} | {r['wall'] * 1e3:.1f} | "
              f"{r['cpu'] * 1e3:.1f} | {r['nfev']} | {r['floor']:.2f} | {alone} | "
              f"{r['err']:.1e} |")
    print(f"\n{p['name']} at equal achieved error (each side's best method, interpolated "
          "between its runs in log-log):\n")
    print("| error | phase best (wall ms) | SciPy best (wall ms) | SciPy / phase, wall | "
          "SciPy / phase, CPU |")
    print("|---|---|---|---|---|")
    for e in p["equal"]:
        (pw, pm), (sw, sm) = e["wall"]
        (pc, _), (sc, _) = e["cpu"]
        print(f"| {e['err']:.0e} | {pm} {pw * 1e3:.1f} | {sm} {sw * 1e3:.1f} | {sw / pw:.2f} | "
              f"{sc / pc:.2f} |")


def summary(problems):
    print("\n### Goals\n")
    print("| problem | phase's time / (its nfev x f alone): worst, wall and CPU | "
          "SciPy's best / phase's best at equal error: worst, wall and CPU |")
    print("|---|---|---|")
    for p in problems:
        ph = [r for r in p["rows"] if r["who"] == "phase"]
        fw = max(r["floor_wall"] for r in ph)
        fc = max(r["floor_cpu"] for r in ph)
        rw = min(e["wall"][1][0] / e["wall"][0][0] for e in p["equal"]) if p["equal"] else np.nan
        rc = min(e["cpu"][1][0] / e["cpu"][0][0] for e in p["equal"]) if p["equal"] else np.nan
        print(f"| {p['name']} | {fw:.2f}, {fc:.2f} (goal <= 1.5) | {rw:.2f}, {rc:.2f} "
              "(goal >= 2) |")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--quick", action="store_true", help="rtol 1e-4 and 1e-8 only")
    parser.add_argument("--problems", default=",".join(PROBLEMS))
    parser.add_argument("--budget", type=float, default=0.8,
                        help="seconds of repeats per measurement (the best run counts)")
    args = parser.parse_args()
    rtols = [1e-4, 1e-8] if args.quick else [1e-4, 1e-6, 1e-8, 1e-10]
    print(f"python {sys.version.split()[0]}, numpy {np.__version__}, scipy {scipy.__version__}")
    start = time.perf_counter()
    problems = []
    for name in args.problems.split(","):
        p = run_problem(name, rtols, budget=args.budget)
        print_problem(p)
        sys.stdout.flush()
        problems.append(p)
    summary(problems)
    print(f"\n(total {time.perf_counter() - start:.0f} s)")


if __name__ == "__main__":
    main()
