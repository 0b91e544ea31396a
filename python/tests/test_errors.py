"""Bad input raises a Python exception naming the problem; it never crashes the interpreter."""
import signal

import numpy as np
import pytest

import phase


def decay(t, y):
    return -y


class Boom(Exception):
    pass


def test_wrong_shape_of_y0():
    with pytest.raises(ValueError, match="1-dimensional"):
        phase.solve_ivp(decay, [0, 1], [[1.0, 2.0]])


def test_nan_in_y0():
    with pytest.raises(ValueError, match="finite.*index 1"):
        phase.solve_ivp(decay, [0, 1], [1.0, np.nan])


def test_complex_y0_is_a_type_error():
    with pytest.raises(TypeError, match="complex"):
        phase.solve_ivp(decay, [0, 1], [1.0 + 1j])


@pytest.mark.parametrize("method", ["RK45", "DOP853", "Radau", "rk4"])
def test_wrong_shape_returned_by_fun(method):
    with pytest.raises(ValueError, match=r"fun has shape \(3,\), expected \(2,\)"):
        phase.solve_ivp(lambda t, y: np.zeros(3), [0, 1], [1.0, 2.0], method=method,
                        first_step=0.1)


def test_complex_or_non_numeric_return_of_fun():
    with pytest.raises(TypeError, match="complex"):
        phase.solve_ivp(lambda t, y: y * 1j, [0, 1], [1.0])
    with pytest.raises(TypeError, match="real numbers"):
        phase.solve_ivp(lambda t, y: ["a"], [0, 1], [1.0])


@pytest.mark.parametrize("method", ["RK45", "Radau", "rk4"])
def test_exception_in_fun_propagates_unchanged(method):
    err = Boom("from the right-hand side")
    calls = []

    def f(t, y):
        calls.append(t)
        if len(calls) > 5:
            raise err
        return -y

    with pytest.raises(Boom) as info:
        phase.solve_ivp(f, [0, 10], [1.0], method=method, first_step=0.1)
    assert info.value is err
    # And the interpreter goes on working: a second run succeeds.
    assert phase.solve_ivp(decay, [0, 1], [1.0]).success


def test_exception_in_event_or_jac_propagates():
    def bad_event(t, y):
        raise Boom("event")

    with pytest.raises(Boom):
        phase.solve_ivp(decay, [0, 1], [1.0], events=bad_event)

    def bad_jac(t, y):
        raise Boom("jac")

    with pytest.raises(Boom):
        phase.solve_ivp(decay, [0, 1], [1.0], method="Radau", jac=bad_jac)
    with pytest.raises(ValueError, match=r"jac has shape \(1, 2\)"):
        phase.solve_ivp(decay, [0, 1], [1.0], method="Radau", jac=lambda t, y: np.zeros((1, 2)))


def test_keyboard_interrupt_stops_the_integration():
    count = [0]

    def f(t, y):
        count[0] += 1
        if count[0] == 10:
            signal.raise_signal(signal.SIGINT)
        return -y

    with pytest.raises(KeyboardInterrupt):
        phase.solve_ivp(f, [0, 1e6], [1.0], max_step=1.0)
    assert count[0] < 20


def test_unknown_method_lists_the_valid_ones():
    with pytest.raises(ValueError, match="unknown method 'rk99'.*RK45.*dopri5"):
        phase.solve_ivp(decay, [0, 1], [1.0], method="rk99")
    with pytest.raises(TypeError, match="method must be a name"):
        phase.solve_ivp(decay, [0, 1], [1.0], method=object)


def test_unknown_option_names_it_and_lists_the_valid_ones():
    with pytest.raises(ValueError, match="unknown option 'min_step' for method 'dopri5'"):
        phase.solve_ivp(decay, [0, 1], [1.0], min_step=1e-3)
    with pytest.raises(ValueError, match="newton_tolerance"):
        phase.solve_ivp(decay, [0, 1], [1.0], method="backward_euler", first_step=0.1,
                        newton_tol=1e-3)


def test_bad_arguments():
    with pytest.raises(ValueError, match="max_step"):
        phase.solve_ivp(decay, [0, 1], [1.0], max_step=0)
    with pytest.raises(ValueError, match="first_step"):
        phase.solve_ivp(decay, [0, 1], [1.0], first_step=-1)
    with pytest.raises(ValueError, match="exceeds bounds"):
        phase.solve_ivp(decay, [0, 1], [1.0], first_step=5)
    with pytest.raises(ValueError, match="t_span"):
        phase.solve_ivp(decay, [0, np.nan], [1.0])
    with pytest.raises(ValueError, match="t_span"):
        phase.solve_ivp(decay, [0], [1.0])
    with pytest.raises(ValueError, match="not properly sorted"):
        phase.solve_ivp(decay, [0, 1], [1.0], t_eval=[0.5, 0.2])
    with pytest.raises(ValueError, match="not within"):
        phase.solve_ivp(decay, [0, 1], [1.0], t_eval=[2.0])
    with pytest.raises(ValueError, match="atol"):
        phase.solve_ivp(decay, [0, 1], [1.0, 2.0], atol=[1e-6, 1e-6, 1e-6])
    with pytest.raises(ValueError, match="fixed steps: give first_step"):
        phase.solve_ivp(decay, [0, 1], [1.0], method="rk4")
    with pytest.raises(ValueError, match="events need an adaptive method"):
        phase.solve_ivp(decay, [0, 1], [1.0], method="rk4", first_step=0.1,
                        events=lambda t, y: y[0] - 0.5)
    with pytest.raises(TypeError, match="callable"):
        phase.solve_ivp(None, [0, 1], [1.0])
    with pytest.raises(TypeError, match="args"):
        phase.solve_ivp(decay, [0, 1], [1.0], args=1)


def test_a_failing_run_reports_status_minus_one():
    # y' = y^2, y(0) = 1 blows up at t = 1.
    res = phase.solve_ivp(lambda t, y: y ** 2, [0, 2], [1.0])
    assert res.status == -1 and not res.success
    assert "below the resolution of t" in res.message
    assert res.t[-1] < 1.0
    assert res.failure == "step_too_small"
    assert phase.solve_ivp(decay, [0, 1], [1.0]).failure == "none"


def test_a_newton_failure_is_named():
    # Backward Euler's z = 1 + 0.6 z^2 has no real root: Newton fails at the first step.
    class Square(phase.OdeSystem):
        def __init__(self):
            super().__init__()
            self.y = np.array([1.0])

        def dimension(self):
            return 1

        def get_state(self, x):
            x[:] = self.y

        def set_state(self, x):
            self.y[:] = x

        def evaluate_derivatives(self, x, t, dxdt):
            dxdt[:] = x * x

    r = phase.integrate(Square(), 0.0, 0.9, method="backward_euler", dt=0.6, max_step_splits=0)
    assert not r.ok
    assert r.failure == "newton_failed"
    assert "Newton's method did not converge" in r.message
    # In halves: y1 = y0 + 0.15 y1^2 has a root where y1 = 1 + 0.3 y1^2 has none.
    square = Square()
    r = phase.integrate(square, 0.0, 0.3, method="backward_euler", dt=0.3)
    assert r.ok, r.message
    assert r.steps == 1 and r.split_steps == 1 and r.split_pieces == 2
    half = (1 - np.sqrt(1 - 0.6)) / 0.3
    expected = (1 - np.sqrt(1 - 0.6 * half)) / 0.3
    assert abs(square.y[0] - expected) < 1e-9 * expected
