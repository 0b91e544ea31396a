"""How f is called and read (python_rhs.cpp's fast paths and their fall-backs): every kind of
result SciPy accepts gives the same solution, extra args of any count arrive in order."""
import numpy as np
import pytest

import phase

RESULTS = {
    "float64 array": lambda v: np.array(v),
    "list of floats": lambda v: [float(x) for x in v],
    "tuple of floats": lambda v: tuple(float(x) for x in v),
    "list with an int": lambda v: [float(v[0]), 0] if v[1] == 0 else [float(v[0]), float(v[1])],
    "float32 array": lambda v: np.array(v, dtype=np.float32).astype(np.float64).astype(np.float32),
    "strided view": lambda v: np.repeat(np.array(v), 2)[::2],
    "big-endian": lambda v: np.array(v, dtype=">f8"),
    "column": lambda v: np.array(v).reshape(2, 1).ravel(),
}


@pytest.mark.parametrize("kind", list(RESULTS))
def test_every_kind_of_result_gives_the_oscillator(kind):
    make = RESULTS[kind]
    rtol = 1e-5 if kind == "float32 array" else 1e-10
    sol = phase.solve_ivp(lambda t, y: make([y[1], -y[0]]), (0, 3), [1.0, 0.0], method="DOP853",
                          rtol=1e-10, atol=1e-12)
    assert sol.success
    np.testing.assert_allclose(sol.y[:, -1], [np.cos(3), -np.sin(3)], rtol=rtol, atol=rtol)


@pytest.mark.parametrize("count", [0, 1, 6, 7, 12])
def test_extra_args_arrive_in_order(count):
    args = tuple(float(k + 1) for k in range(count))

    def f(t, y, *a):
        assert a == args
        # y' = -(sum of k * a_k) y / (sum of k^2)... = -y for these a_k = k
        w = sum((k + 1) * v for k, v in enumerate(a)) / max(1, sum((k + 1) ** 2 for k in range(count)))
        return np.array([-(w if count else 1.0) * y[0]])

    sol = phase.solve_ivp(f, (0, 1), [1.0], args=args, rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(sol.y[0, -1], np.exp(-1), rtol=1e-8)


def test_a_wrong_result_still_raises_with_the_shapes():
    with pytest.raises(ValueError, match=r"fun has shape \(3,\), expected \(2,\)"):
        phase.solve_ivp(lambda t, y: [1.0, 2.0, 3.0], (0, 1), [1.0, 0.0])
    with pytest.raises(ValueError, match=r"fun has shape \(3,\), expected \(2,\)"):
        phase.solve_ivp(lambda t, y: np.zeros(3), (0, 1), [1.0, 0.0])
    with pytest.raises(TypeError, match="complex"):
        phase.solve_ivp(lambda t, y: np.zeros(2, dtype=complex), (0, 1), [1.0, 0.0])
    with pytest.raises(ZeroDivisionError):
        phase.solve_ivp(lambda t, y: [1 / 0, 0.0], (0, 1), [1.0, 0.0])


class Decay(phase.OdeSystem):
    """x' = -x, the lecture's four functions."""

    def __init__(self):
        super().__init__()
        self.x = np.array([1.0])

    def dimension(self):
        return 1

    def get_state(self, x):
        x[:] = self.x

    def set_state(self, x):
        self.x[:] = x

    def evaluate_derivatives(self, x, t, dxdt):
        dxdt[:] = -x


def test_an_odesystem_subclass_is_called_through_its_methods():
    s = Decay()
    r = phase.integrate(s, 0, 1, method="dop853", rtol=1e-11, atol=1e-13)
    assert r.ok
    np.testing.assert_allclose(s.x, [np.exp(-1)], rtol=1e-9)


def test_a_missing_method_and_an_attribute_error_inside_one_are_told_apart():
    class NoDerivatives(Decay):
        evaluate_derivatives = None  # shadows Decay's: not callable

    class Missing(phase.OdeSystem):
        def __init__(self):
            super().__init__()

        def dimension(self):
            return 1

        def get_state(self, x):
            x[:] = 1.0

        def set_state(self, x):
            pass

    class Broken(Decay):
        def evaluate_derivatives(self, x, t, dxdt):
            return self.no_such_attribute

    with pytest.raises(TypeError, match="must define evaluate_derivatives"):
        phase.integrate(Missing(), 0, 1, method="rk4", dt=0.1)
    with pytest.raises(TypeError):
        phase.integrate(NoDerivatives(), 0, 1, method="rk4", dt=0.1)
    with pytest.raises(AttributeError, match="no_such_attribute"):
        phase.integrate(Broken(), 0, 1, method="rk4", dt=0.1)
