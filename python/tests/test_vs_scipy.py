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
