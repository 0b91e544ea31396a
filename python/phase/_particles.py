"""phase.ParticleSystem: a particle system built from Python, run in C++.

The system is phase::ParticleSystem itself (a phase.OdeSystem implemented in C++): phase.integrate
runs it with no Python in the loop and the GIL released, and every method applies, the
symplectic and Baraff–Witkin ones included (it is a mechanical system). The state is
[x1, v1, x2, v2, ...], 6 numbers per particle.

    ps = phase.ParticleSystem()
    ps.add_particle(position=(0, 0, 0), velocity=(1, 2, 0), mass=1.0)
    ps.add_force("gravity", g=(0, -9.81, 0))
    r = phase.integrate(ps, 0.0, 1.0, method="dop853", rtol=1e-10, output_times=[0.5, 1.0])
"""
import numpy as np

from . import _phase

# Each force: its parameters with their defaults (_REQUIRED: must be given).
_REQUIRED = object()
_FORCES = {
    "gravity": {"g": (0.0, -9.81, 0.0)},
    "drag": {"coefficient": _REQUIRED},
    "springs": {"pairs": _REQUIRED, "stiffness": _REQUIRED, "damping": 0.0, "rest_length": None},
    "spring": {"i": _REQUIRED, "j": _REQUIRED, "stiffness": _REQUIRED, "damping": 0.0,
               "rest_length": None},
    "anchor_spring": {"particle": _REQUIRED, "anchor": _REQUIRED, "stiffness": _REQUIRED,
                      "damping": 0.0, "rest_length": None},
}
_COLLIDERS = {
    "plane": {"point": (0.0, 0.0, 0.0), "normal": (0.0, 1.0, 0.0), "restitution": 0.0,
              "friction": 0.0},
    "sphere": {"center": _REQUIRED, "radius": _REQUIRED, "restitution": 0.0, "friction": 0.0},
}


def _parameters(kind, table, what, given):
    if kind not in table:
        raise ValueError(f"unknown {what} '{kind}'; known: " + ", ".join(table))
    known = table[kind]
    unknown = [k for k in given if k not in known]
    if unknown:
        raise ValueError(f"{kind}: unknown parameter '{unknown[0]}'; its parameters are: "
                         + ", ".join(known))
    out = {}
    for name, default in known.items():
        if name in given:
            out[name] = given[name]
        elif default is _REQUIRED:
            raise ValueError(f"{kind}: parameter '{name}' is required (parameters: "
                             + ", ".join(known) + ")")
        else:
            out[name] = default
    return out


def _number(value, what):
    if isinstance(value, (complex, np.complexfloating)):
        raise TypeError(f"{what} must be a real number, got a complex one")
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise TypeError(f"{what} must be a real number, got {type(value).__name__}") from None
    if not np.isfinite(v):
        raise ValueError(f"{what} must be finite, got {v}")
    return v


def _index(value, what):
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
        raise TypeError(f"{what} must be a particle index (int), got {type(value).__name__}")
    return int(value)


class ParticleSystem(_phase._ParticleSystem):
    """Point masses in 3-D under composable forces (C++ phase::ParticleSystem).

    Particles: add_particle(position, velocity, mass, fixed) or add_particles(...) for arrays;
    a fixed particle never moves. Forces: add_force(kind, **parameters) with kind one of
    gravity (g), drag (coefficient), spring (i, j, stiffness, damping, rest_length), springs
    (pairs, stiffness, damping, rest_length), anchor_spring (particle, anchor, stiffness,
    damping, rest_length); rest_length None means the current distance. Colliders (act after
    each step, as in a scene): add_collider("plane", point, normal, restitution, friction) or
    add_collider("sphere", center, radius, restitution, friction); with colliders,
    phase.integrate takes fixed steps of dt (required) with every method, as a scene does.

    Reading: state(), positions, velocities, masses, fixed, derivatives(x, t), fun(t, y) (SciPy's
    signature), energy(x) -> (kinetic, potential), energies(states). set_state(x) writes.
    """

    def __init__(self):
        super().__init__()

    def add_particle(self, position=(0.0, 0.0, 0.0), velocity=(0.0, 0.0, 0.0), mass=1.0,
                     fixed=False):
        """Adds one particle and returns its index."""
        return self._add_particles(position, velocity, _number(mass, "mass"), bool(fixed), 1)

    def add_particles(self, positions, velocities=(0.0, 0.0, 0.0), masses=1.0, fixed=False):
        """Adds N particles (positions (N, 3); velocities (N, 3) or (3,); masses and fixed (N,)
        or scalars) and returns the index of the first."""
        count = np.shape(positions)[0] if np.ndim(positions) == 2 else -1
        if count < 0:
            raise ValueError(f"positions has shape {np.shape(positions)}, expected (N, 3)")
        return self._add_particles(positions, velocities, masses, np.asarray(fixed, dtype=bool),
                                   count)

    def add_force(self, kind, **parameters):
        """Adds a force (see the class's documentation); ValueError for an unknown kind or
        parameter, naming it."""
        p = _parameters(kind, _FORCES, "force", parameters)
        try:
            if kind == "gravity":
                self._add_gravity(p["g"])
            elif kind == "drag":
                self._add_drag(_number(p["coefficient"], "drag: coefficient"))
            elif kind == "spring":
                rest = p["rest_length"]
                self._add_springs([[_index(p["i"], "spring: i"), _index(p["j"], "spring: j")]],
                                  _number(p["stiffness"], "spring: stiffness"),
                                  _number(p["damping"], "spring: damping"),
                                  None if rest is None else _number(rest, "spring: rest_length"))
            elif kind == "springs":
                pairs = np.asarray(p["pairs"])
                if pairs.size and not np.issubdtype(pairs.dtype, np.integer):
                    raise TypeError("springs: pairs must hold particle indices (ints), got dtype "
                                    + str(pairs.dtype))
                self._add_springs(pairs.reshape(-1, 2) if pairs.size == 0 else pairs,
                                  p["stiffness"], p["damping"], p["rest_length"])
            elif kind == "anchor_spring":
                rest = p["rest_length"]
                self._add_anchor_spring(
                    _index(p["particle"], "anchor_spring: particle"), p["anchor"],
                    _number(p["stiffness"], "anchor_spring: stiffness"),
                    _number(p["damping"], "anchor_spring: damping"),
                    None if rest is None else _number(rest, "anchor_spring: rest_length"))
        except ValueError as e:
            message = str(e)
            if not message.startswith(kind):
                raise ValueError(f"{kind}: {message}") from None
            raise

    def add_collider(self, kind, **parameters):
        """Adds a plane or sphere collider (see the class's documentation)."""
        p = _parameters(kind, _COLLIDERS, "collider", parameters)
        restitution = _number(p["restitution"], f"{kind}: restitution")
        friction = _number(p["friction"], f"{kind}: friction")
        if kind == "plane":
            self._add_plane(p["point"], p["normal"], restitution, friction)
        else:
            self._add_sphere(p["center"], _number(p["radius"], "sphere: radius"), restitution,
                             friction)

    def __repr__(self):
        return (f"<phase.ParticleSystem: {self.particle_count} particles, forces "
                f"{self.forces()}, colliders {self.colliders()}>")
