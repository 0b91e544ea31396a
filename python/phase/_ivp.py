"""phase.solve_ivp: SciPy 1.10's solve_ivp interface over the C++ drivers.

Only argument handling and the result's shape live here; the stepping loop, the step-size
control, t_eval output and event location run in C++ (_phase._solve_ivp_core), which calls
back into Python for fun (and jac, and the event functions) only.
"""
import math
import warnings

import numpy as np

from . import _phase
from ._options import method_options

# SciPy's names -> phase's (only those phase has; see _scipy_methods()).
_SCIPY_WANTED = {
    "RK23": ("bs3",),
    "RK45": ("dopri5",),
    "DOP853": ("dop853",),
    # Stiff: Radau IIA and BDF as SciPy's; LSODA's explicit/stiff switching is phase's auto.
    "Radau": ("radau5",),
    "BDF": ("bdf",),
    "LSODA": ("auto",),
}


def _scipy_methods():
    have = set(_phase.methods())
    out = {}
    for scipy_name, candidates in _SCIPY_WANTED.items():
        for c in candidates:
            if c in have:
                out[scipy_name] = c
                break
    return out


SCIPY_METHODS = _scipy_methods()
_EPS = np.finfo(float).eps


class OdeResult(dict):
    """SciPy's result: a dict whose keys are also attributes (t, y, sol, t_events, y_events,
    nfev, njev, nlu, status, message, success)."""

    def __getattr__(self, name):
        try:
            return self[name]
        except KeyError as e:
            raise AttributeError(name) from e

    __setattr__ = dict.__setitem__
    __delattr__ = dict.__delitem__

    def __repr__(self):
        keys = ", ".join(f"{k}=..." for k in self)
        return f"OdeResult({keys})"


class OdeSolution:
    """The dense output: callable on a scalar t (-> shape (n,)) or an array (-> (n, len(t))).

    Each step of the method holds its continuous extension sampled at Chebyshev–Lobatto
    points, evaluated here by barycentric interpolation (exact for the method's polynomial
    interpolant). Outside [t_min, t_max] the first or last step's polynomial extrapolates.
    """

    def __init__(self, breaks_s, samples, direction):
        self._breaks = np.asarray(breaks_s, dtype=float)
        self._samples = np.asarray(samples, dtype=float)
        self._direction = float(direction)
        k = self._samples.shape[1] if self._samples.ndim == 3 else 4
        j = np.arange(k)
        self._nodes = 0.5 * (1.0 - np.cos(np.pi * j / (k - 1)))
        self._nodes[0], self._nodes[-1] = 0.0, 1.0
        w = (-1.0) ** j
        w[0] *= 0.5
        w[-1] *= 0.5
        self._weights = w
        self.ts = self._direction * self._breaks
        self.n_segments = max(len(self._breaks) - 1, 0)
        self.t_min = float(min(self.ts[0], self.ts[-1]))
        self.t_max = float(max(self.ts[0], self.ts[-1]))

    def __call__(self, t):
        t = np.asarray(t, dtype=float)
        if t.ndim > 1:
            raise ValueError("`t` must be a float or a 1-D array.")
        n = self._samples.shape[2]
        s = self._direction * np.atleast_1d(t)
        if self.n_segments == 0:
            y0 = self._samples[0, 0] if self._samples.shape[0] else np.zeros(n)
            out = np.repeat(np.asarray(y0).reshape(n, 1), len(s), axis=1)
            return out[:, 0] if t.ndim == 0 else out
        idx = np.clip(np.searchsorted(self._breaks, s, side="right") - 1, 0, self.n_segments - 1)
        a, b = self._breaks[idx], self._breaks[idx + 1]
        span = b - a
        u = np.where(span != 0, (s - a) / np.where(span != 0, span, 1.0), 0.0)
        diff = u[:, None] - self._nodes[None, :]
        exact = diff == 0
        hit = exact.any(axis=1)
        diff[exact] = 1.0
        c = self._weights[None, :] / diff
        c[hit] = exact[hit].astype(float)
        values = np.einsum("pk,pkn->np", c, self._samples[idx]) / c.sum(axis=1)[None, :]
        return values[:, 0] if t.ndim == 0 else values


def _resolve_method(method):
    if not isinstance(method, str):
        raise TypeError("method must be a name (phase.methods() or one of SciPy's: "
                        + ", ".join(SCIPY_METHODS) + "), got " + type(method).__name__)
    if method in SCIPY_METHODS:
        return SCIPY_METHODS[method]
    if method in _SCIPY_WANTED:
        raise ValueError(f"method '{method}' is not available in phase yet; valid methods: "
                         + ", ".join(list(SCIPY_METHODS) + _phase.methods()))
    if method not in _phase.methods():
        raise ValueError(f"unknown method '{method}'; valid methods: "
                         + ", ".join(list(SCIPY_METHODS) + _phase.methods()))
    return method


def _real_vector(value, what):
    a = np.asarray(value)
    if np.iscomplexobj(a):
        raise TypeError(f"{what} is complex: phase integrates real systems only (split it into "
                        "real and imaginary parts)")
    try:
        return a.astype(float)
    except (TypeError, ValueError) as e:
        raise TypeError(f"{what} must hold real numbers: {e}") from None


def _dense_matrix(value, what, n):
    if hasattr(value, "toarray"):  # scipy.sparse, without importing SciPy
        value = value.toarray()
    a = _real_vector(value, what)
    if a.shape != (n, n):
        raise ValueError(f"{what} has shape {a.shape}, expected {(n, n)}")
    return a


def _events(events):
    if events is None:
        return []
    if callable(events):
        events = [events]
    out = []
    for e in events:
        if not callable(e):
            raise TypeError("events must be callables event(t, y) (or a list of them)")
        out.append((e, bool(getattr(e, "terminal", False)), float(getattr(e, "direction", 0))))
    return out


def solve_ivp(fun, t_span, y0, method="RK45", t_eval=None, dense_output=False, events=None,
              vectorized=False, args=None, first_step=None, max_step=np.inf, rtol=1e-3,
              atol=1e-6, jac=None, jac_sparsity=None, **options):
    """Solves y' = fun(t, y), y(t_span[0]) = y0, as scipy.integrate.solve_ivp (SciPy 1.10).

    method: a name from phase.methods(), or SciPy's RK23, RK45, DOP853, Radau, BDF, LSODA
    (phase.SCIPY_METHODS says which phase method each one runs). A fixed-step method takes
    first_step as its step. Further keyword arguments are the method's own settings
    (phase.method_info(name)['options']); any other raises ValueError. `vectorized` is
    accepted and ignored (fun is always called with 1-D y). The stepping runs in C++; fun, jac
    and the events are called from it with the GIL taken only for those calls.
    """
    name = _resolve_method(method)
    opts = method_options(name, options)
    if not callable(fun):
        raise TypeError("fun must be callable: fun(t, y) -> dy/dt")
    if args is not None:
        try:
            args = tuple(args)
        except TypeError:
            raise TypeError("args should be a tuple") from None
    else:
        args = ()
    try:
        t0, tf = (float(v) for v in t_span)
    except (TypeError, ValueError):
        raise ValueError("t_span must be a pair of real numbers (t0, tf)") from None
    y0 = _real_vector(y0, "y0")
    if not (math.isfinite(t0) and (math.isfinite(tf) or y0.size == 0)):
        raise ValueError("t_span must be finite")
    if y0.ndim != 1:
        raise ValueError(f"`y0` must be 1-dimensional, got shape {y0.shape}")
    if not np.all(np.isfinite(y0)):
        raise ValueError("`y0` must be finite: it holds NaN or infinity at index "
                         + str(int(np.flatnonzero(~np.isfinite(y0))[0])))
    n = y0.size
    rtol = float(rtol)
    if not rtol >= 0 or not math.isfinite(rtol):
        raise ValueError("`rtol` must be a non-negative finite number")
    if rtol < 100 * _EPS:
        warnings.warn(f"`rtol` is too low, setting to {100 * _EPS}")
        rtol = 100 * _EPS
    atol = np.asarray(_real_vector(atol, "atol"), dtype=float)
    if atol.ndim > 0 and atol.shape != (n,):
        raise ValueError(f"`atol` has wrong shape {atol.shape}, expected () or ({n},)")
    if np.any(atol < 0) or not np.all(np.isfinite(atol)):
        raise ValueError("`atol` must be non-negative and finite")
    # The C++ driver wants atol > 0; SciPy allows 0 where rtol covers the component.
    atol = np.maximum(atol, 1e-300)
    max_step = float(max_step)
    if not max_step > 0:
        raise ValueError("`max_step` must be positive.")
    if first_step is None:
        first_step = 0.0
    else:
        first_step = float(first_step)
        if not first_step > 0:
            raise ValueError("`first_step` must be positive.")
        if first_step > abs(tf - t0) and tf != t0:
            raise ValueError("`first_step` exceeds bounds.")
    direction = 1.0 if tf >= t0 else -1.0
    output_times = []
    if t_eval is not None:
        t_eval = _real_vector(t_eval, "t_eval")
        if t_eval.ndim != 1:
            raise ValueError("`t_eval` must be 1-dimensional.")
        if np.any(t_eval < min(t0, tf)) or np.any(t_eval > max(t0, tf)):
            raise ValueError("Values in `t_eval` are not within `t_span`.")
        d = np.diff(t_eval)
        if (tf > t0 and np.any(d <= 0)) or (tf < t0 and np.any(d >= 0)):
            raise ValueError("Values in `t_eval` are not properly sorted.")
        output_times = list(direction * t_eval)
    evs = _events(events)
    if jac is not None and not callable(jac):
        jac = _dense_matrix(jac, "jac", n)
    elif callable(jac):
        user_jac = jac

        def jac(t, y, *a):
            j = user_jac(t, y, *a)
            return j.toarray() if hasattr(j, "toarray") else j
    if jac_sparsity is not None:
        jac_sparsity = _dense_matrix(jac_sparsity, "jac_sparsity", n)

    if n == 0:  # nothing to integrate (SciPy's empty case)
        ts = np.array([t0, tf]) if t_eval is None else t_eval
        return OdeResult(t=ts, y=np.zeros((0, len(ts))),
                         sol=OdeSolution([direction * t0, direction * tf], np.zeros((1, 4, 0)),
                                         direction) if dense_output else None,
                         t_events=[np.zeros(0) for _ in evs] if evs else None,
                         y_events=[np.zeros(0) for _ in evs] if evs else None,
                         nfev=0, njev=0, nlu=0, status=0,
                         message="The solver successfully reached the end of the integration "
                                 "interval.", success=True, failure="none")

    r = _phase._solve_ivp_core(fun, args, direction * t0, direction * tf, list(y0), direction,
                               name, opts, output_times, bool(dense_output), evs, first_step,
                               max_step, rtol, list(np.atleast_1d(atol)), jac, jac_sparsity)
    ts = direction * r["t"]
    ys = r["y"].T.copy()
    if t_eval is None and t0 == tf:  # SciPy reports the start twice on an empty interval
        ts = np.array([t0, tf])
        ys = np.repeat(y0.reshape(n, 1), 2, axis=1)
    sol = None
    if dense_output:
        sol = OdeSolution(r["breaks"], r["samples"], direction)
        if sol.n_segments == 0:
            sol = OdeSolution([direction * t0, direction * tf],
                              np.repeat(y0.reshape(1, 1, n), 4, axis=1), direction)
    t_events = y_events = None
    if evs:
        t_events = [direction * te for te in r["t_events"]]
        # SciPy's shape for an event that never happened: (0,).
        y_events = [ye if ye.shape[0] else np.zeros(0) for ye in r["y_events"]]
    status = r["status"]
    return OdeResult(t=ts, y=ys, sol=sol, t_events=t_events, y_events=y_events,
                     nfev=int(r["nfev"]), njev=int(r["njev"]), nlu=int(r["nlu"]),
                     status=status, message=r["message"], success=status >= 0,
                     failure=r["failure"])
