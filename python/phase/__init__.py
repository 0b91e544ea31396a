"""phase from Python: the C++ ODE steppers and drivers with Python right-hand sides.

    import numpy as np, phase
    sol = phase.solve_ivp(lambda t, y: -y, (0, 1), [1.0], rtol=1e-8)
    print(sol.y[0, -1], np.exp(-1))
"""
from ._phase import OdeSystem, IntegrateResult, methods, method_info, default_method
from ._phase import set_threads, threads, hardware_threads
from ._phase import Scene, SceneError, load_scene, parse_scene, builtin_scene, builtin_systems
from ._ivp import solve_ivp, OdeResult, OdeSolution, SCIPY_METHODS
from ._system import integrate
from ._particles import ParticleSystem

__all__ = ["OdeSystem", "IntegrateResult", "methods", "method_info", "default_method",
           "solve_ivp", "OdeResult", "OdeSolution", "SCIPY_METHODS", "integrate", "Scene",
           "SceneError", "load_scene", "parse_scene", "builtin_scene", "builtin_systems",
           "ParticleSystem", "set_threads", "threads", "hardware_threads"]
