"""phase.solve_ivp beside scipy.integrate.solve_ivp on one problem, same tolerances: both
within their tolerances of the exact solution (SciPy is only a reference, never a dependency)."""
import numpy as np
import pytest

import phase
from conftest import Y0_RATIONAL, fun_rational, scaled_error, sol_rational

scipy_integrate = pytest.importorskip("scipy.integrate")


@pytest.mark.parametrize("method", ["RK23", "RK45", "DOP853"])
@pytest.mark.parametrize("rtol", [1e-4, 1e-8])
def test_same_problem_same_tolerances(method, rtol):
    atol = rtol * 1e-3
    t_eval = np.linspace(5, 9, 11)
    ours = phase.solve_ivp(fun_rational, [5, 9], Y0_RATIONAL, method=method, rtol=rtol,
                           atol=atol, t_eval=t_eval)
    theirs = scipy_integrate.solve_ivp(fun_rational, [5, 9], Y0_RATIONAL, method=method,
                                       rtol=rtol, atol=atol, t_eval=t_eval)
    exact = sol_rational(t_eval)
    assert np.all(scaled_error(ours.y, exact, rtol, atol) < 5)
    assert np.all(scaled_error(theirs.y, exact, rtol, atol) < 5)
    assert ours.y.shape == theirs.y.shape
    # The same pairs of formulas with similar controllers: similar work.
    assert ours.nfev < 2 * theirs.nfev + 20


def test_a_particle_system_in_cpp_and_its_fun_through_scipy_agree():
    # A hanging chain of springs: phase.integrate runs it in C++, SciPy calls its fun(t, y);
    # both at tight tolerances land on the same state (an independent driver's check of f and
    # of the layout).
    ps = phase.ParticleSystem()
    n = 6
    ps.add_particles(np.column_stack([np.arange(n) * 0.3, np.zeros(n), np.zeros(n)]),
                     masses=0.1, fixed=[i == 0 for i in range(n)])
    ps.add_force("gravity")
    ps.add_force("springs", pairs=[[i, i + 1] for i in range(n - 1)], stiffness=50.0,
                 damping=0.05)
    ps.add_force("drag", coefficient=0.01)
    y0 = ps.state()
    theirs = scipy_integrate.solve_ivp(ps.fun, (0, 2), y0, method="DOP853", rtol=1e-11,
                                       atol=1e-12)
    r = phase.integrate(ps, 0.0, 2.0, method="dop853", rtol=1e-11, atol=1e-12)
    assert r.ok and theirs.success
    np.testing.assert_allclose(ps.state(), theirs.y[:, -1], atol=1e-7)
    assert np.abs(ps.state() - y0).max() > 0.1  # it moved
