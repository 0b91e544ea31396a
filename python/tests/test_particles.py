"""phase.ParticleSystem from Python: closed forms (projectile, mass on a spring), energy with a
symplectic method, colliders, every method, errors; the GIL released and Ctrl-C honoured while
C++ runs a C++ system (particle systems and scenes)."""
import math
import signal
import threading
import time

import numpy as np
import pytest

import phase

G = np.array([0.0, -9.81, 0.0])


def projectiles(count=3):
    """Particles under gravity alone: x(t) = x0 + v0 t + g t^2 / 2."""
    ps = phase.ParticleSystem()
    rng = np.random.default_rng(1)
    x0 = rng.uniform(-1, 1, (count, 3))
    v0 = rng.uniform(-3, 3, (count, 3))
    ps.add_particles(x0, v0, masses=rng.uniform(0.5, 2, count))
    ps.add_force("gravity", g=G)
    return ps, x0, v0


def parabola(x0, v0, t):
    return x0 + v0 * t + 0.5 * G * t ** 2, v0 + G * t


def test_layout_derivatives_and_energy_of_a_projectile():
    ps = phase.ParticleSystem()
    assert ps.add_particle(position=(0, 1, 0), velocity=(2, 3, 0.5), mass=2) == 0
    assert ps.add_particle(position=(5, 5, 5), mass=1, fixed=True) == 1
    ps.add_force("gravity")  # default g: 9.81 down y
    assert isinstance(ps, phase.OdeSystem) and ps.dimension == 12 and ps.particle_count == 2
    np.testing.assert_array_equal(ps.state(), [0, 1, 0, 2, 3, 0.5, 5, 5, 5, 0, 0, 0])
    # f = [v1, F1/m1, v2, F2/m2]; a fixed particle has zero derivative.
    np.testing.assert_allclose(ps.derivatives(), [2, 3, 0.5, 0, -9.81, 0] + [0] * 6)
    np.testing.assert_array_equal(ps.fixed, [False, True])
    np.testing.assert_array_equal(ps.masses, [2, 1])
    kinetic, potential = ps.energy()
    assert kinetic == pytest.approx(0.5 * 2 * (4 + 9 + 0.25))
    # -m g . x over both particles (the fixed one too), zero at the origin.
    assert potential == pytest.approx(2 * 9.81 * 1 + 1 * 9.81 * 5)
    # fun(t, y) is f with SciPy's signature.
    y = np.arange(12.0)
    np.testing.assert_array_equal(ps.fun(0.0, y), ps.derivatives(y, 0.0))


@pytest.mark.parametrize("method", ["rk4", "dopri5", "dop853", "verlet", "radau5",
                                    "baraff_witkin", "auto"])
def test_projectile_follows_the_exact_parabola(method):
    # Every method of order >= 2 is exact on a quadratic up to rounding; baraff_witkin (order
    # 1) too, as gravity's Jacobian is zero and its step is then exact in v, first order in x,
    # so it gets a loose bound.
    ps, x0, v0 = projectiles()
    times = np.linspace(0.1, 1.0, 10)
    r = phase.integrate(ps, 0.0, 1.0, method=method, dt=0.01, rtol=1e-10, atol=1e-12,
                        output_times=times)
    assert r.ok and r.t == 1.0
    states = r.states.reshape(len(times), -1, 6)
    for k, t in enumerate(times):
        x, v = parabola(x0, v0, t)
        tol = 0.06 if method == "baraff_witkin" else 1e-9
        np.testing.assert_allclose(states[k, :, :3], x, atol=tol)
        np.testing.assert_allclose(states[k, :, 3:], v, atol=1e-9)
    x, v = parabola(x0, v0, 1.0)
    np.testing.assert_allclose(ps.positions, x, atol=0.06 if method == "baraff_witkin" else 1e-9)


def test_every_method_runs_a_particle_system():
    for method in phase.methods():
        ps, x0, v0 = projectiles(2)
        r = phase.integrate(ps, 0.0, 0.5, method=method, dt=1e-3, rtol=1e-9, atol=1e-12)
        assert r.ok, (method, r.message)
        x, v = parabola(x0, v0, 0.5)
        # euler and the first-order methods: error dt t |g| / 2 in x.
        np.testing.assert_allclose(ps.positions, x, atol=5e-3, err_msg=method)


def test_solve_ivp_on_the_systems_fun():
    ps, x0, v0 = projectiles()
    sol = phase.solve_ivp(ps.fun, (0, 2), ps.state(), method="DOP853", rtol=1e-10, atol=1e-12)
    assert sol.success
    x, v = parabola(x0, v0, 2.0)
    np.testing.assert_allclose(sol.y[:, -1].reshape(-1, 6)[:, :3], x, atol=1e-9)


def oscillator(k=4.0, m=0.25, amplitude=0.3, speed=0.5):
    """A mass on a zero-length anchor spring: F = -k x, so x(t) = A cos(w t), y = (B / w) sin(w t)
    with w = sqrt(k / m): an ellipse around the anchor (never through it)."""
    ps = phase.ParticleSystem()
    ps.add_particle(position=(amplitude, 0, 0), velocity=(0, speed, 0), mass=m)
    ps.add_force("anchor_spring", particle=0, anchor=(0, 0, 0), stiffness=k, rest_length=0)
    w = math.sqrt(k / m)
    return ps, w, lambda t: np.array([amplitude * np.cos(w * t), speed / w * np.sin(w * t), 0 * t])


def test_mass_on_a_spring_is_the_exact_cosine():
    ps, w, exact = oscillator()
    times = np.linspace(0, 10, 41)
    r = phase.integrate(ps, 0.0, 10.0, method="dop853", rtol=1e-11, atol=1e-13,
                        output_times=times)
    assert r.ok
    np.testing.assert_allclose(r.states[:, :3], exact(times).T, atol=1e-8)
    # The energy is k A^2 / 2 + m B^2 / 2 all along.
    kinetic, potential = ps.energies(r.states)
    total = 0.5 * 4.0 * 0.3 ** 2 + 0.5 * 0.25 * 0.5 ** 2
    np.testing.assert_allclose(kinetic + potential, total, rtol=1e-8)


def test_two_masses_on_a_spring_oscillate_at_the_reduced_mass_frequency():
    # Along x, rest length 1, stretched by 0.2: l(t) = 1 + 0.2 cos(sqrt(k / mu) t), the centre
    # of mass at rest.
    ps = phase.ParticleSystem()
    m1, m2, k = 1.0, 3.0, 12.0
    ps.add_particle(position=(0, 0, 0), mass=m1)
    ps.add_particle(position=(1.2, 0, 0), mass=m2)
    ps.add_force("spring", i=0, j=1, stiffness=k, rest_length=1.0)
    w = math.sqrt(k * (m1 + m2) / (m1 * m2))
    times = np.linspace(0, 5, 21)
    r = phase.integrate(ps, 0, 5, method="vern9", rtol=1e-12, atol=1e-14, output_times=times)
    s = r.states.reshape(len(times), 2, 6)
    np.testing.assert_allclose(s[:, 1, 0] - s[:, 0, 0], 1 + 0.2 * np.cos(w * times), atol=1e-9)
    np.testing.assert_allclose((m1 * s[:, 0, 0] + m2 * s[:, 1, 0]) / (m1 + m2), 0.9, atol=1e-12)


def spring_chain(n=8):
    """A chain of n masses on springs hanging from a fixed first particle, under gravity."""
    ps = phase.ParticleSystem()
    ps.add_particles(np.column_stack([np.arange(n) * 0.3, np.zeros(n), np.zeros(n)]),
                     masses=0.1, fixed=[i == 0 for i in range(n)])
    ps.add_force("gravity")
    ps.add_force("springs", pairs=[[i, i + 1] for i in range(n - 1)], stiffness=50.0)
    return ps


def energy_drift(method, dt, t1=20.0):
    ps = spring_chain()
    times = np.linspace(0, t1, 201)
    r = phase.integrate(ps, 0.0, t1, method=method, dt=dt, output_times=times)
    assert r.ok
    kinetic, potential = ps.energies(r.states)
    total = kinetic + potential
    # Relative to the energy that swings between kinetic and potential (the total starts at 0).
    return np.abs(total - total[0]).max() / np.ptp(kinetic)


def test_a_symplectic_method_conserves_energy_and_euler_does_not():
    verlet = energy_drift("verlet", 2e-3)
    forest_ruth = energy_drift("forest_ruth", 2e-3)
    euler = energy_drift("euler", 2e-3)
    # Verlet's energy error stays O(dt^2) over many periods (no drift); Forest-Ruth's O(dt^4);
    # explicit Euler's grows.
    assert verlet < 5e-3
    assert forest_ruth < verlet
    assert euler > 10 * verlet


def test_drag_decays_velocity_exponentially():
    ps = phase.ParticleSystem()
    ps.add_particle(velocity=(1, -2, 3), mass=2.0)
    ps.add_force("drag", coefficient=0.5)  # v(t) = v0 exp(-k t / m)
    phase.integrate(ps, 0, 3, method="dop853", rtol=1e-11, atol=1e-13)
    np.testing.assert_allclose(ps.velocities[0], np.array([1, -2, 3]) * math.exp(-0.75),
                               rtol=1e-9)
    # x(t) = x0 + v0 m / k (1 - exp(-k t / m))
    np.testing.assert_allclose(ps.positions[0], np.array([1, -2, 3]) * 4 * (1 - math.exp(-0.75)),
                               rtol=1e-9)


def test_a_plane_collider_stops_a_falling_particle():
    ps = phase.ParticleSystem()
    ps.add_particle(position=(0, 1, 0), velocity=(0, 0, 0))
    ps.add_force("gravity")
    ps.add_collider("plane", point=(0, 0, 0), normal=(0, 1, 0), restitution=0.0)
    assert ps.colliders() == ["plane"]
    phase.integrate(ps, 0, 2, method="rk4", dt=1e-3)
    # It fell for sqrt(2 / 9.81) = 0.45 s and then rests on the plane.
    assert abs(ps.positions[0, 1]) < 1e-2 and abs(ps.velocities[0, 1]) < 0.05
    # Without the plane it would be at 1 - 9.81 * 2 = -18.6.


@pytest.mark.parametrize("method", ["dopri5", "radau5", "verlet"])
def test_with_colliders_every_method_takes_fixed_steps(method):
    # An adaptive step would jump far through the plane (gravity alone has no error to
    # control); at fixed steps the ball bounces with restitution 0.5 and never gains energy.
    ps = phase.ParticleSystem()
    ps.add_particle(position=(0, 1, 0))
    ps.add_force("gravity")
    ps.add_collider("plane", restitution=0.5)
    times = np.linspace(0, 3, 301)
    r = phase.integrate(ps, 0, 3, method=method, dt=1e-3, output_times=times)
    assert r.ok and r.steps == 3000
    kinetic, potential = ps.energies(r.states)
    total = kinetic + potential
    # Energy only lost, at the bounces (resting on the plane it jitters by ~ m g^2 dt^2).
    assert np.all(np.diff(total) <= 1e-5 * total[0])
    assert np.all(r.states[:, 1] > -0.05)  # never far below the plane
    assert total[-1] < 0.5 * total[0]  # the bounces took energy
    with pytest.raises(ValueError, match="colliders.*give dt > 0"):
        phase.integrate(ps, 0, 1, method=method)


def test_errors_name_the_problem():
    ps = phase.ParticleSystem()
    ps.add_particle()
    ps.add_particle(position=(1, 0, 0))
    with pytest.raises(ValueError, match="position must be finite"):
        ps.add_particle(position=(0, np.nan, 0))
    with pytest.raises(ValueError, match="velocity must be finite"):
        ps.add_particle(velocity=(0, np.inf, 0))
    with pytest.raises(ValueError, match=r"position has shape \(2,\)"):
        ps.add_particle(position=(0, 0))
    with pytest.raises(ValueError, match=r"positions has shape \(3,\), expected \(N, 3\)"):
        ps.add_particles([0, 0, 0])
    with pytest.raises(ValueError, match="mass must be positive"):
        ps.add_particle(mass=0)
    with pytest.raises(ValueError, match="mass must be finite"):
        ps.add_particle(mass=float("nan"))
    with pytest.raises(ValueError, match=r"drag: unknown parameter 'coeficient'.*coefficient"):
        ps.add_force("drag", coeficient=1.0)
    with pytest.raises(ValueError, match="unknown force 'wind'; known: gravity"):
        ps.add_force("wind")
    with pytest.raises(ValueError, match="spring: parameter 'stiffness' is required"):
        ps.add_force("spring", i=0, j=1)
    with pytest.raises(IndexError, match="springs: end 7 is not a particle"):
        ps.add_force("spring", i=0, j=7, stiffness=1.0)
    with pytest.raises(ValueError, match="spring: .*stiffness"):
        ps.add_force("spring", i=0, j=1, stiffness=-1.0)
    with pytest.raises(ValueError, match=r"gravity: g has shape \(2,\)"):
        ps.add_force("gravity", g=(0, 1))
    with pytest.raises(ValueError, match="drag: coefficient must be >= 0"):
        ps.add_force("drag", coefficient=-1.0)
    with pytest.raises(ValueError, match="plane: normal must not be zero"):
        ps.add_collider("plane", normal=(0, 0, 0))
    with pytest.raises(ValueError, match="restitution must be in"):
        ps.add_collider("sphere", center=(0, 0, 0), radius=1, restitution=2)
    with pytest.raises(ValueError, match=r"state has shape \(5,\), expected \(12,\)"):
        ps.set_state(np.zeros(5))
    with pytest.raises(ValueError, match="state must be finite"):
        ps.set_state(np.full(12, np.nan))
    with pytest.raises(TypeError, match="position must hold real numbers"):
        ps.add_particle(position=(1j, 0, 0))
    with pytest.raises(ValueError, match="unknown option"):
        phase.integrate(ps, 0, 1, method="rk4", dt=0.1, newton_tolerance=1)
    # Nothing half-written: the failed calls added nothing.
    assert ps.particle_count == 2 and ps.forces() == [] and ps.colliders() == []
    np.testing.assert_array_equal(ps.state(), [0] * 6 + [1, 0, 0, 0, 0, 0])


def big_cloud(count=1500):
    ps = phase.ParticleSystem()
    rng = np.random.default_rng(2)
    x0 = rng.uniform(-1, 1, (count, 3))
    v0 = rng.uniform(-1, 1, (count, 3))
    ps.add_particles(x0, v0)
    ps.add_force("gravity", g=G)
    return ps, x0, v0


def test_the_gil_is_released_while_a_particle_system_runs(ticks_while):
    ps, _, _ = big_cloud()
    wall, ticks = ticks_while(lambda: phase.integrate(ps, 0.0, 5.0, method="rk4", dt=1e-3))
    # With the GIL held the thread could not run at all while C++ steps (it has no switch
    # interval inside a C++ call); released, it ticks all along.
    assert wall > 0.05, "the run is too short to tell"
    assert ticks >= 0.2 * wall / 0.002


def interrupt_main_after(seconds):
    main = threading.main_thread().ident
    timer = threading.Timer(seconds, signal.pthread_kill, (main, signal.SIGINT))
    timer.start()
    return timer


def test_ctrl_c_interrupts_a_long_particle_run_between_steps():
    ps, x0, v0 = big_cloud(300)
    timer = interrupt_main_after(0.3)
    start = time.monotonic()
    try:
        with pytest.raises(KeyboardInterrupt):
            phase.integrate(ps, 0.0, 1e7, method="rk4", dt=1e-3)  # hours without Ctrl-C
    finally:
        timer.cancel()
        timer.join()
    assert time.monotonic() - start < 10
    # Nothing half-written: the system holds the state after one whole step, every particle at
    # the same time t = n dt, on its exact parabola (rk4 is exact on a quadratic).
    x, v = ps.positions, ps.velocities
    t = (v0[:, 1] - v[:, 1]) / 9.81
    assert t[0] > 0
    np.testing.assert_allclose(t, t[0], rtol=1e-9)
    n = t[0] / 1e-3
    assert abs(n - round(n)) < 1e-3
    xt, vt = parabola(x0, v0, round(n) * 1e-3)
    np.testing.assert_allclose(x, xt, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(v, vt, rtol=1e-9, atol=1e-9)


def test_ctrl_c_interrupts_an_adaptive_particle_run():
    ps, w, _ = oscillator()
    timer = interrupt_main_after(0.3)
    try:
        with pytest.raises(KeyboardInterrupt):
            phase.integrate(ps, 0.0, 1e9, method="dop853", rtol=1e-12, atol=1e-14)
    finally:
        timer.cancel()
        timer.join()
    # The energy of the state left is that of the orbit: a whole step, not a partial one.
    kinetic, potential = ps.energy()
    assert kinetic + potential == pytest.approx(0.5 * 4.0 * 0.3 ** 2 + 0.5 * 0.25 * 0.5 ** 2,
                                                rel=1e-6)


def test_ctrl_c_interrupts_a_long_scene_run_and_the_gil_is_released(ticks_while):
    scene = phase.builtin_scene("pendulum")

    def run():
        timer = interrupt_main_after(0.5)
        try:
            with pytest.raises(KeyboardInterrupt):
                scene.run(duration=1e7, fps=1e-6, integrator="rk4", dt=1e-3)
        finally:
            timer.cancel()
            timer.join()

    wall, ticks = ticks_while(run)
    assert wall < 10
    assert ticks >= 0.2 * wall / 0.002
    assert np.all(np.isfinite(scene.state()))


def test_a_sphere_collider_holds_a_particle_on_its_surface():
    ps = phase.ParticleSystem()
    ps.add_particle(position=(0, 2, 0))
    ps.add_force("gravity")
    ps.add_collider("sphere", center=(0, 0, 0), radius=1.0)
    phase.integrate(ps, 0, 2, method="rk4", dt=1e-3)
    # Dropped on the top of the unit sphere, it rests there (falling alone: y = 2 - 19.6).
    assert np.linalg.norm(ps.positions[0]) == pytest.approx(1.0, abs=1e-2)


def test_thread_counts_give_bit_identical_runs():
    before = phase.threads()
    assert phase.hardware_threads() >= 1 and before >= 1
    states = []
    try:
        for n in (1, 2):
            phase.set_threads(n)
            assert phase.threads() == n
            ps, _, _ = big_cloud(10000)  # past the grain of a per-particle loop: chunked
            ps.add_force("drag", coefficient=0.1)
            # A few steps: with 2 threads on a loaded machine each parallel region may wait.
            phase.integrate(ps, 0.0, 0.003, method="rk4", dt=1e-3)
            states.append(ps.state())
        with pytest.raises(ValueError):
            phase.set_threads(0)
    finally:
        phase.set_threads(before)
    np.testing.assert_array_equal(states[0], states[1])
