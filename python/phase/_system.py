"""phase.integrate: a phase.OdeSystem subclass through the C++ driver."""
import math

import numpy as np

from . import _phase
from ._options import method_options


def integrate(system, t0, t1, method=_phase.default_method, dt=0.0, rtol=1e-6, atol=1e-9,
              max_step=math.inf, max_steps=100_000_000, adaptive=True, output_times=None,
              max_step_splits=10, **options):
    """Advances `system` (a phase.OdeSystem) from t0 to t1 with phase::integrate.

    The options are those of phase::IntegrateOptions: method (phase.methods()), dt (the step of
    a fixed-step method, the first step of an adaptive one; 0 = automatic), rtol, atol,
    max_step (hmax), max_steps, adaptive, output_times (the result's times and states then hold
    the state at each), max_step_splits (fixed steps: a step on which Newton fails is taken in
    halves, at most this many times halved; 0: the run fails there); further keyword arguments are the method's own settings
    (phase.method_info(method)['options']). The final state is in the system. Returns a
    phase.IntegrateResult (status, ok, message, t, steps, evaluations, ...).
    """
    if not isinstance(system, _phase.OdeSystem):
        raise TypeError("integrate: system must be a phase.OdeSystem, got "
                        + type(system).__name__)
    times = [] if output_times is None else [float(v) for v in np.asarray(output_times).ravel()]
    return _phase._integrate(system, float(t0), float(t1), method, float(dt), bool(adaptive),
                             float(rtol), float(atol), float(max_step), int(max_steps),
                             int(max_step_splits), times,
                             method_options(method, options))
