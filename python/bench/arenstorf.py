"""phase.solve_ivp against scipy.integrate.solve_ivp on the Arenstorf orbit (HNW I, II.0):
wall time, f evaluations, the error at the end of one period, and the cost of one Python call
of f alone (the floor: wall time >= nfev x cost of f).

    PYTHONPATH=build/release/python /usr/bin/python3 python/bench/arenstorf.py
"""
import time

import numpy as np
import scipy.integrate

import phase

MU = 0.012277471
MU2 = 1 - MU
T = 17.0652165601579625588917206249
Y0 = np.array([0.994, 0.0, 0.0, -2.00158510637908252240537862224])


def arenstorf(t, y):
    y1, y2, v1, v2 = y
    d1 = ((y1 + MU) ** 2 + y2 ** 2) ** 1.5
    d2 = ((y1 - MU2) ** 2 + y2 ** 2) ** 1.5
    return np.array([v1, v2,
                     y1 + 2 * v2 - MU2 * (y1 + MU) / d1 - MU * (y1 - MU2) / d2,
                     y2 - 2 * v1 - MU2 * y2 / d1 - MU * y2 / d2])


def best_of(fn, repeats=5):
    best, out = np.inf, None
    for _ in range(repeats):
        start = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - start)
    return best, out


def f_cost():
    y = Y0.copy()
    n = 5000
    best = np.inf
    for _ in range(7):  # the best of several: the machine is shared
        start = time.perf_counter()
        for _ in range(n):
            arenstorf(0.0, y)
        best = min(best, (time.perf_counter() - start) / n)
    return best


def main():
    cost = f_cost()
    print(f"one Python call of f: {cost * 1e6:.2f} us")
    print(f"{'method':7} {'rtol':6} {'who':6} {'wall ms':>8} {'nfev':>6} {'us/f':>6} "
          f"{'wall/(nfev*f)':>13} {'end error':>10}")
    for method in ("RK45", "DOP853"):
        for rtol in (1e-6, 1e-9):
            atol = rtol * 1e-3
            for who, solve in (("phase", phase.solve_ivp), ("scipy", scipy.integrate.solve_ivp)):
                wall, r = best_of(lambda: solve(arenstorf, [0, T], Y0, method=method, rtol=rtol,
                                                atol=atol))
                err = np.abs(r.y[:2, -1] - Y0[:2]).max()
                print(f"{method:7} {rtol:6.0e} {who:6} {wall * 1e3:8.2f} {r.nfev:6d} "
                      f"{wall / r.nfev * 1e6:6.2f} {wall / (r.nfev * cost):13.2f} {err:10.2e}")


if __name__ == "__main__":
    main()
