"""Shared problems: SciPy's rational test problem (test_ivp.py) with its exact solution and
SciPy's error measure, and the harmonic oscillator; a ticking thread for the GIL tests."""
import threading
import time

import numpy as np
import pytest


def fun_rational(t, y):
    return np.array([y[1] / t, y[1] * (y[0] + 2 * y[1] - 1) / (t * (y[0] - 1))])


def jac_rational(t, y):
    return np.array([[0, 1 / t],
                     [-2 * y[1] ** 2 / (t * (y[0] - 1) ** 2),
                      (y[0] + 4 * y[1] - 1) / (t * (y[0] - 1))]])


def sol_rational(t):
    t = np.asarray(t, dtype=float)
    return np.asarray((t / (t + 10), 10 * t / (t + 10) ** 2))


def scaled_error(y, y_true, rtol, atol):
    """The RMS over components of the error in units of the tolerance, per time."""
    e = (y - y_true) / (atol + rtol * np.abs(y_true))
    return np.linalg.norm(e, axis=0) / np.sqrt(e.shape[0])


Y0_RATIONAL = [1 / 3, 2 / 9]


@pytest.fixture
def rational():
    return fun_rational, jac_rational, sol_rational


def _ticks_while(run):
    """Runs run() while another Python thread ticks every millisecond or so; returns the wall
    time of run() and how many ticks fell inside it."""
    ticks = []
    stop = threading.Event()

    def count():
        while not stop.is_set():
            ticks.append(time.monotonic())
            time.sleep(0.001)

    thread = threading.Thread(target=count)
    thread.start()
    try:
        time.sleep(0.01)
        start = time.monotonic()
        run()
        end = time.monotonic()
    finally:
        stop.set()
        thread.join()
    return end - start, len([t for t in ticks if start < t < end])


@pytest.fixture
def ticks_while():
    return _ticks_while
