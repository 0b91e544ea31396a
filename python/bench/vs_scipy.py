"""phase.solve_ivp against scipy.integrate.solve_ivp, same Python right-hand side (issue 14's
benchmark): Arenstorf and Pleiades (RK45, DOP853 against phase's dopri5, dop853), Robertson and
the Oregonator (Radau, BDF, LSODA against phase's radau5, bdf, auto), rtol 1e-4 ... 1e-10.

For each run: wall time (best of a few repeats), f evaluations, the achieved error at the end
against a tight reference, wall / (nfev x cost of one Python call of f) (the floor is 1), and for
phase the ratio SciPy's best method's wall time / phase's at the same achieved error (SciPy's
work-precision curves interpolated in log-log; '*' where phase's error lies outside SciPy's
range and the end segment is extrapolated). No Jacobian is given: both sides difference f.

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
METHODS = {
    "explicit": [("RK45", "dopri5"), ("DOP853", "dop853")],
    "stiff": [("Radau", "radau5"), ("BDF", "bdf"), ("LSODA", "auto")],
}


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
    """Best wall time of up to 3 runs, fewer when one run takes more than budget/3 seconds."""
    best, out, spent = np.inf, None, 0.0
    for _ in range(3):
        start = time.perf_counter()
        out = fn()
        wall = time.perf_counter() - start
        best, spent = min(best, wall), spent + wall
        if spent > budget:
            break
    return best, out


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


def at_equal_error(curve, e):
    """Wall time on a (errors, walls) curve at error e, interpolated in log-log; and whether e
    lies outside the curve (then the end segment is extrapolated)."""
    errs, walls = (np.asarray(v, dtype=float) for v in curve)
    order = np.argsort(errs)
    le, lw = np.log(errs[order]), np.log(walls[order])
    x = np.log(e)
    outside = x < le[0] or x > le[-1]
    if len(le) == 1:
        return float(walls[0]), True
    if x <= le[0]:
        k = 0
    elif x >= le[-1]:
        k = len(le) - 2
    else:
        k = int(np.searchsorted(le, x)) - 1
    span = le[k + 1] - le[k]
    slope = (lw[k + 1] - lw[k]) / span if span != 0 else 0.0
    return float(np.exp(lw[k] + slope * (x - le[k]))), bool(outside)


def run_problem(name, rtols, budget):
    f, t_span, y0, atol_scale, measure, kind = PROBLEMS[name]
    ref = reference(f, t_span, y0, kind)
    check = error(scipy_check(f, t_span, y0, kind), ref, measure)
    cost = f_cost(f, y0)
    rows = []
    for rtol in rtols:
        atol = rtol * atol_scale
        for scipy_name, phase_name in METHODS[kind]:
            # Interleaved: phase and SciPy measured side by side, so load changes hit both.
            for who, solve, method in (("phase", phase.solve_ivp, phase_name),
                                       ("scipy", scipy.integrate.solve_ivp, scipy_name)):
                wall, r = timed(lambda: solve(f, t_span, y0, method=method, rtol=rtol, atol=atol),
                                budget)
                rows.append(dict(problem=name, who=who, method=method, rtol=rtol, wall=wall,
                                 nfev=int(r.nfev), ok=bool(r.success),
                                 err=error(r.y[:, -1], ref, measure)))
    for row in rows:
        row["floor"] = row["wall"] / (row["nfev"] * cost)
    for row in rows:
        if row["who"] != "phase":
            continue
        best, extrapolated = np.inf, False
        for scipy_name, _ in METHODS[kind]:
            pts = [(s["err"], s["wall"]) for s in rows
                   if s["who"] == "scipy" and s["method"] == scipy_name and s["ok"]]
            if not pts:
                continue
            w, out = at_equal_error(list(zip(*pts)), max(row["err"], 1e-300))
            if w < best:
                best, extrapolated = w, out
        row["vs_scipy"] = best / row["wall"]
        row["extrapolated"] = extrapolated
    return dict(name=name, cost=cost, check=check, rows=rows, measure=measure)


def print_problem(p):
    print(f"\n### {p['name']}: one Python call of f {p['cost'] * 1e6:.2f} us; reference error "
          f"(against SciPy's own tight run) {p['check']:.1e}; error {p['measure']}\n")
    print("| method | rtol | wall ms | nfev | us / f | wall / (nfev x f) | error | "
          "SciPy's best / phase |")
    print("|---|---|---|---|---|---|---|---|")
    for r in p["rows"]:
        ratio = ""
        if r["who"] == "phase":
            ratio = f"{r['vs_scipy']:.2f}" + ("*" if r["extrapolated"] else "")
        flag = "" if r["ok"] else " (failed)"
        print(f"| {r['who']} {r['method']}{flag} | {r['rtol']:.0e} | {r['wall'] * 1e3:.1f} | "
              f"{r['nfev']} | {r['wall'] / r['nfev'] * 1e6:.2f} | {r['floor']:.2f} | "
              f"{r['err']:.1e} | {ratio} |")


def summary(problems):
    print("\n### Goals\n")
    print("| problem | phase wall / (nfev x f): worst | SciPy's best / phase: worst, best |")
    print("|---|---|---|")
    for p in problems:
        ph = [r for r in p["rows"] if r["who"] == "phase"]
        floor = max(r["floor"] for r in ph)
        ratios = [r["vs_scipy"] for r in ph]
        print(f"| {p['name']} | {floor:.2f} (goal <= 1.5) | {min(ratios):.2f}, {max(ratios):.2f} "
              "(goal >= 2) |")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--quick", action="store_true", help="rtol 1e-4 and 1e-8 only")
    parser.add_argument("--problems", default=",".join(PROBLEMS))
    args = parser.parse_args()
    rtols = [1e-4, 1e-8] if args.quick else [1e-4, 1e-6, 1e-8, 1e-10]
    print(f"python {sys.version.split()[0]}, numpy {np.__version__}, scipy {scipy.__version__}")
    start = time.perf_counter()
    problems = []
    for name in args.problems.split(","):
        p = run_problem(name, rtols, budget=1.0)
        print_problem(p)
        sys.stdout.flush()
        problems.append(p)
    summary(problems)
    print(f"\n(total {time.perf_counter() - start:.0f} s)")


if __name__ == "__main__":
    main()
