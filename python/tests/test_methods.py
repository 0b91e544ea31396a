"""Every phase method through solve_ivp and through a phase.OdeSystem subclass, on the
harmonic oscillator x'' = -x (x(0) = 1, v(0) = 0: x = cos t, v = -sin t)."""
import numpy as np
import pytest

import phase

T = 2.0
EXACT = np.array([np.cos(T), -np.sin(T)])
FIRST_ORDER = [m for m in phase.methods() if phase.method_info(m)["needs"] == ""]
SECOND_ORDER = [m for m in phase.methods() if phase.method_info(m)["needs"] != ""]


def oscillator(t, y):
    return np.array([y[1], -y[0]])


def fixed_step_tolerance(order, h):
    return 2.0 * h ** order  # global error ~ C h^p with C of order one on [0, 2]


def test_the_registry_is_listed():
    assert "dopri5" in phase.methods() and phase.default_method == "dopri5"
    assert phase.SCIPY_METHODS["RK45"] == "dopri5"
    for scipy_name, name in phase.SCIPY_METHODS.items():
        assert name in phase.methods(), scipy_name


@pytest.mark.parametrize("method", FIRST_ORDER)
def test_solve_ivp_with_every_method(method):
    info = phase.method_info(method)
    if info["adaptive"]:
        res = phase.solve_ivp(oscillator, [0, T], [1.0, 0.0], method=method, rtol=1e-8,
                              atol=1e-10, dense_output=True)
        tol = 1e-5
    else:
        h = 0.01
        res = phase.solve_ivp(oscillator, [0, T], [1.0, 0.0], method=method, first_step=h,
                              dense_output=True)
        tol = fixed_step_tolerance(info["order"], h)
    assert res.success, res.message
    np.testing.assert_allclose(res.y[:, -1], EXACT, atol=tol)
    tc = np.linspace(0, T, 7)
    np.testing.assert_allclose(res.sol(tc), np.vstack((np.cos(tc), -np.sin(tc))), atol=2 * tol)
    # Backwards from T to 0 too (the binding integrates in s = -t).
    back = phase.solve_ivp(oscillator, [T, 0], EXACT, method=method, rtol=1e-8, atol=1e-10,
                           first_step=None if info["adaptive"] else 0.01)
    np.testing.assert_allclose(back.y[:, -1], [1.0, 0.0], atol=tol)


def test_fixed_step_methods_converge_at_their_order():
    for method in ["euler", "rk4", "midpoint"]:
        order = phase.method_info(method)["order"]
        errors = []
        for h in (0.02, 0.01):
            res = phase.solve_ivp(oscillator, [0, T], [1.0, 0.0], method=method, first_step=h)
            errors.append(np.abs(res.y[:, -1] - EXACT).max())
        assert np.log2(errors[0] / errors[1]) == pytest.approx(order, abs=0.3), method


@pytest.mark.parametrize("method", SECOND_ORDER)
def test_second_order_methods_are_refused_by_name(method):
    with pytest.raises(ValueError, match=method):
        phase.solve_ivp(oscillator, [0, 1], [1.0, 0.0], method=method, first_step=0.1)


class Oscillator(phase.OdeSystem):
    """The seed's interface: the state lives in Python, the buffers are C++'s."""

    def __init__(self):
        super().__init__()
        self.x = np.array([1.0, 0.0])
        self.views = []

    def dimension(self):
        return 2

    def get_state(self, x):
        x[:] = self.x

    def set_state(self, x):
        self.x[:] = x

    def evaluate_derivatives(self, x, t, dxdt):
        if len(self.views) < 2:
            self.views.append((x.flags.owndata, dxdt.flags.owndata, x.flags.writeable))
        dxdt[0] = x[1]
        dxdt[1] = -x[0]


@pytest.mark.parametrize("method", FIRST_ORDER)
def test_subclassed_ode_system_with_every_method(method):
    system = Oscillator()
    info = phase.method_info(method)
    dt = 0.0 if info["adaptive"] else 0.01
    tol = 1e-5 if info["adaptive"] else fixed_step_tolerance(info["order"], 0.01)
    r = phase.integrate(system, 0.0, T, method=method, dt=dt, rtol=1e-8, atol=1e-10)
    assert r.ok and r.status == "finished" and r.t == T
    assert r.evaluations > 0
    np.testing.assert_allclose(system.x, EXACT, atol=tol)
    np.testing.assert_allclose(system.state(), EXACT, atol=tol)
    # NumPy views of the C++ buffers, not copies; x is read-only.
    assert system.views[0] == (False, False, False)


def test_integrate_output_times_and_options():
    system = Oscillator()
    times = np.linspace(0, T, 5)
    r = phase.integrate(system, 0.0, T, method="rosenbrock23", rtol=1e-6, atol=1e-9,
                        output_times=times)
    np.testing.assert_array_equal(r.times, times)
    np.testing.assert_allclose(r.states, np.column_stack((np.cos(times), -np.sin(times))),
                               atol=1e-4)
    with pytest.raises(ValueError, match="newton"):
        phase.integrate(Oscillator(), 0.0, 1.0, method="backward_euler", dt=0.1, bogus=1)
    r = phase.integrate(Oscillator(), 0.0, 1.0, method="backward_euler", dt=0.1,
                        newton_tolerance=1e-12)
    assert r.ok


def test_subclass_without_init_or_methods_is_an_error():
    class Incomplete(phase.OdeSystem):
        def __init__(self):
            super().__init__()

        def dimension(self):
            return 2

    with pytest.raises(TypeError, match="get_state"):
        phase.integrate(Incomplete(), 0.0, 1.0)
    with pytest.raises(TypeError, match="OdeSystem"):
        phase.integrate(object(), 0.0, 1.0)


def test_other_threads_run_while_solve_ivp_calls_a_python_f(ticks_while):
    # solve_ivp keeps the GIL while it integrates (every call of f needs it, and taking it at
    # each call cost about 0.1 us of a 1 us call); the interpreter still hands it to other
    # threads at its switch interval while f's bytecode runs.
    solution = []

    def run():
        solution.append(phase.solve_ivp(lambda t, y: -y, (0, 20), np.ones(3), method="rk4",
                                        first_step=1e-4))

    wall, ticks = ticks_while(run)
    assert solution[0].success
    assert wall > 0.05, "the run is too short to tell"
    assert ticks >= 0.1 * wall / 0.002
