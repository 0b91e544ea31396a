"""Scenes from Python: loading, parse errors with their location, running in C++."""
import os

import numpy as np
import pytest

import phase

SCENES = os.path.join(os.path.dirname(__file__), "..", "..", "scenes")


def test_a_builtin_pendulum_conserves_energy():
    assert "pendulum" in phase.builtin_systems()
    scene = phase.builtin_scene("pendulum")
    r = scene.run(duration=1.0, fps=20, integrator="dop853", rtol=1e-10, atol=1e-12)
    assert r["status"] == "finished"
    np.testing.assert_allclose(r["t"], np.linspace(0, 1, 21), atol=1e-12)
    assert r["states"].shape == (21, scene.dimension)
    total = r["kinetic"] + r["potential"]
    assert np.ptp(total) < 1e-6 * max(1.0, abs(total[0]))


def test_load_scene_file_and_run_a_little():
    scene = phase.load_scene(os.path.join(SCENES, "swinging-ball.toml"))
    assert scene.integrator == "rk4" and scene.fps == 30 and scene.is_particle_system
    r = scene.run(duration=0.1)
    assert r["t"][-1] == pytest.approx(0.1) and r["states"].shape[1] == scene.dimension
    assert np.all(np.isfinite(r["states"]))


def test_parse_errors_carry_file_line_and_column():
    with pytest.raises(phase.SceneError, match=r"^bad\.toml:2:14: \[simulation\] integrator"):
        phase.parse_scene("[simulation]\nintegrator = 3\n", "bad.toml")
    with pytest.raises(ValueError):  # SceneError is a ValueError
        phase.parse_scene("[simulation\n")
    with pytest.raises(ValueError, match="nope"):
        phase.builtin_scene("nope")
    with pytest.raises(ValueError, match="integrator"):
        phase.builtin_scene("pendulum").run(integrator="rk99")
