// Scene files: TOML tables -> a Scene. Every table is read through a TableReader, so every
// mistake is reported with its file, line and column, and an unknown key is an error.
#include "phase/scene/load_scene.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <array>
#include <numbers>

#include "phase/ode/number_format.hpp"
#include "phase/ode/stepper.hpp"
#include "phase/particles/colliders/plane_collider.hpp"
#include "phase/particles/colliders/sphere_collider.hpp"
#include "phase/particles/forces/aerodynamics.hpp"
#include "phase/particles/forces/anchor_spring.hpp"
#include "phase/particles/forces/gravity.hpp"
#include "phase/particles/forces/springs.hpp"
#include "phase/particles/forces/turbulence.hpp"
#include "phase/particles/forces/viscous_drag.hpp"
#include "phase/particles/systems/circle.hpp"
#include "phase/particles/systems/cloth.hpp"
#include "phase/particles/systems/pendulum.hpp"
#include "phase/particles/systems/string.hpp"
#include "table_reader.hpp"

namespace phase {
namespace {

using detail::Range;
using detail::TableReader;

constexpr double kDegrees = std::numbers::pi / 180;

/// Calls `each` with a reader and the index (from 1) of every table of the array of tables
/// `key` ([[key]]).
template <class F>
void forEachTable(TableReader& root, std::string_view key, F each) {
  const toml::array* list = root.array(key);
  if (!list) return;
  unsigned index = 0;
  for (const toml::node& node : *list) {
    const std::string context = "[[" + std::string(key) + "]] #" + std::to_string(++index);
    if (!node.is_table())
      root.fail(node, std::string(key) + ": expected [[" + std::string(key) + "]] tables");
    TableReader reader(*node.as_table(), context, root.source());
    each(reader, index);
    reader.finish();
  }
}

/// Runs `body` and turns the std::invalid_argument a builder throws into a located error.
template <class F>
void located(const TableReader& reader, F body) {
  try {
    body();
  } catch (const std::invalid_argument& e) {
    reader.failHere(std::string("is invalid: ") + e.what());
  }
}

void readSimulation(TableReader& root, Scene& scene) {
  const toml::table* t = root.table("simulation");
  if (!t) return;
  TableReader r(*t, "[simulation]", root.source());
  SceneSettings& s = scene.settings;
  s.integrator = r.text("integrator", s.integrator);
  s.dt = r.number("dt", s.dt, Range::positive);
  s.rtol = r.number("rtol", s.rtol, Range::positive);
  s.atol = r.number("atol", s.atol, Range::positive);
  s.duration = r.number("duration", s.duration, Range::nonNegative);
  s.fps = r.number("fps", s.fps, Range::positive);
  s.threads = r.whole("threads", s.threads, 1, 4096);
  s.maxStepSplits = r.whole("max_step_splits", s.maxStepSplits, 0, 30);
  if (const toml::table* options = r.table("options")) {
    // The integrator's own settings: any value as text, each checked by makeStepper, which
    // knows the method's names and ranges, so that an error points at its own line.
    for (const auto& [key, value] : *options) {
      std::string text;
      if (const auto* v = value.as_string()) {
        text = v->get();
      } else if (const auto* i = value.as_integer()) {
        text = std::to_string(i->get());
      } else if (const auto* f = value.as_floating_point()) {
        text = formatNumber(f->get());
      } else if (const auto* b = value.as_boolean()) {
        text = b->get() ? "true" : "false";
      } else {
        r.fail(value, "options." + std::string(key.str()) + ": expected a number, text or boolean");
      }
      const std::string name(key.str());
      try {
        (void)makeStepper(s.integrator, MethodOptions().set(name, text));
      } catch (const std::invalid_argument& e) {
        r.fail(value, "options." + name + ": " + e.what());
      }
      s.options.set(name, text);
    }
  }
  r.finish();
}

void readOutput(TableReader& root, Scene& scene) {
  const toml::table* t = root.table("output");
  if (!t) return;
  TableReader r(*t, "[output]", root.source());
  scene.settings.output = r.text("folder", scene.settings.output);
  if (const toml::array* formats = r.array("formats")) {
    for (const toml::node& n : *formats) {
      const auto format = n.value<std::string>();
      static constexpr std::array<std::string_view, 5> kFormats = {"csv", "vtk", "obj", "vdb",
                                                                   "npz"};
      if (!format || std::find(kFormats.begin(), kFormats.end(), *format) == kFormats.end()) {
        r.fail(n, "formats: expected \"csv\", \"vtk\", \"obj\", \"vdb\" or \"npz\"");
      }
      scene.settings.formats.push_back(*format);
    }
  }
  // --format vdb: the density volume's voxel and kernel (VolumeSettings).
  VolumeSettings& v = scene.settings.volume;
  v.voxelSize = r.number("voxel_size", v.voxelSize, Range::positive);
  v.kernelRadius = r.number("kernel_radius", v.kernelRadius, Range::positive);
  if (v.kernelRadius < 1 || v.kernelRadius > 8) {
    r.fail(*r.node("kernel_radius"),
           "kernel_radius: expected voxels between 1 and 8, got " + formatNumber(v.kernelRadius));
  }
  r.finish();
}

SpringFamily readFamily(TableReader& cloth, std::string_view key, SpringFamily family) {
  const toml::table* t = cloth.table(key);
  if (!t) return family;
  TableReader r(*t, cloth.context() + "." + std::string(key), cloth.source());
  family.stiffness = r.number("stiffness", family.stiffness, Range::positive);
  family.damping = r.number("damping", family.damping, Range::nonNegative);
  r.finish();
  return family;
}

void readString(TableReader& r, ParticleSystem& system) {
  StringOptions o;
  o.particles = r.whole("particles", o.particles, 2);
  o.mass = r.number("mass", o.mass, Range::positive);
  o.stiffness = r.number("stiffness", o.stiffness, Range::positive);
  o.damping = r.number("damping", o.damping, Range::nonNegative);
  o.length = r.number("length", o.length, Range::positive);
  o.angle = r.number("angle", o.angle);
  const Vec3 origin = r.vector("origin", Vec3::Zero());
  const bool pinTop = r.boolean("pin_top", true);
  located(r, [&] { addString(system, o, origin, pinTop); });
}

void readPendulum(TableReader& r, ParticleSystem& system) {
  PendulumOptions o;
  o.mass = r.number("mass", o.mass, Range::positive);
  o.stiffness = r.number("stiffness", o.stiffness, Range::positive);
  o.damping = r.number("damping", o.damping, Range::nonNegative);
  o.length = r.number("length", o.length, Range::positive);
  o.angle = r.number("angle", o.angle);
  const Vec3 pivot = r.vector("pivot", Vec3::Zero());
  located(r, [&] { addPendulum(system, o, pivot); });
}

void readCloth(TableReader& r, ParticleSystem& system) {
  ClothOptions o;
  o.columns = r.whole("columns", o.columns, 2, 1000);
  o.rows = r.whole("rows", o.rows, 2, 1000);
  o.width = r.number("width", o.width, Range::positive);
  o.height = r.number("height", o.height, Range::positive);
  o.mass = r.number("mass", o.mass, Range::positive);
  o.structural = readFamily(r, "structural", o.structural);
  o.shear = readFamily(r, "shear", o.shear);
  o.flex = readFamily(r, "flex", o.flex);
  o.maxStretch = r.number("max_stretch", o.maxStretch, Range::positive);
  o.origin = r.vector("origin", o.origin);
  o.orientation = r.text("orientation", o.orientation);
  if (o.orientation != "vertical" && o.orientation != "horizontal") {
    r.failHere("orientation: expected \"vertical\" or \"horizontal\", got \"" + o.orientation +
               "\"");
  }
  o.name = r.text("name", o.name);  // its object in OBJ exports
  o.pin = r.text("pin", o.pin);
  if (o.pin != "none" && o.pin != "top-edge" && o.pin != "top-corners" && o.pin != "corners" &&
      o.pin != "left-edge") {
    r.fail(*r.node("pin"),
           "pin: expected one of \"none\", \"top-edge\", \"top-corners\", "
           "\"corners\", \"left-edge\", got \"" +
               o.pin + "\"");
  }
  if (const toml::array* pins = r.array("pinned")) {
    const std::size_t count = static_cast<std::size_t>(o.rows * o.columns);
    for (const toml::node& n : *pins) {
      // Only an integer is read as one: toml++ would convert a float, out of range for 1e39.
      const auto i = n.is_integer() ? n.value<std::int64_t>() : std::nullopt;
      if (!n.is_integer() || !i || *i < 0 || static_cast<std::size_t>(*i) >= count) {
        r.fail(n, "pinned: index past the last particle (the cloth has " + std::to_string(count) +
                      " particles, indices 0.." + std::to_string(count - 1) + ")");
      }
      o.pinnedIndices.push_back(static_cast<std::size_t>(*i));
    }
  }
  // Self-collision: a thickness below half the particle spacing, so that a flat cloth's own
  // neighbours are never within it (5 mm unless the cloth is finer: a quarter of its spacing).
  const bool selfCollision = r.boolean("self_collision", false);
  const double spacing = std::min(o.width / (o.columns - 1), o.height / (o.rows - 1));
  const double thickness = r.number("thickness", std::min(0.005, 0.25 * spacing), Range::positive);
  if (r.has("thickness") && !(thickness < 0.5 * spacing)) {
    r.fail(*r.node("thickness"), "thickness: must be below half the particle spacing (" +
                                     formatNumber(0.5 * spacing) + " m here), got " +
                                     formatNumber(thickness));
  }
  located(r, [&] { addCloth(system, o); });
  if (selfCollision) {
    const Surface& surface = system.surfaces().back();
    const auto triangles = std::span<const Triangle>(system.triangles())
                               .subspan(surface.firstTriangle, surface.triangleCount);
    system.selfCollision().addSurface(triangles, thickness, system.state());
  }
}

void readPoints(TableReader& r, ParticleSystem& system) {
  const toml::array* positions = r.array("positions");
  if (!positions) r.failHere("is missing the required key 'positions'");
  const double mass = r.number("mass", 1.0, Range::positive);
  const std::size_t first = system.particleCount();
  for (const toml::node& n : *positions) {
    const toml::array* a = n.as_array();
    if (!a || a->size() != 3) r.fail(n, "positions: expected [x, y, z] arrays");
    Particle p;
    for (int i = 0; i < 3; ++i) {
      const auto x = a->get(static_cast<std::size_t>(i))->value<double>();
      if (!x) r.fail(n, "positions: expected numbers");
      p.position[i] = *x;
    }
    p.mass = mass;
    system.addParticle(p);
  }
  if (const toml::array* velocities = r.array("velocities")) {
    if (velocities->size() != positions->size()) {
      r.fail(*velocities,
             "velocities: expected one per position (" + std::to_string(positions->size()) + ")");
    }
    for (std::size_t k = 0; k < velocities->size(); ++k) {
      const toml::array* a = velocities->get(k)->as_array();
      if (!a || a->size() != 3)
        r.fail(*velocities->get(k), "velocities: expected [x, y, z] arrays");
      Vec3 v;
      for (int i = 0; i < 3; ++i)
        v[i] = a->get(static_cast<std::size_t>(i))->value<double>().value_or(0);
      system.setVelocity(first + k, v);
    }
  }
  if (const toml::array* pins = r.array("pinned")) {
    for (const toml::node& n : *pins) {
      // Only an integer is read as one: toml++ would convert a float, out of range for 1e39.
      const auto i = n.is_integer() ? n.value<std::int64_t>() : std::nullopt;
      if (!n.is_integer() || !i || *i < 0 || static_cast<std::size_t>(*i) >= positions->size()) {
        r.fail(n, "pinned: index past the last point (" + std::to_string(positions->size()) +
                      " points)");
      }
      system.setPinned(first + static_cast<std::size_t>(*i), true);
    }
  }
}

void readEmitter(TableReader& r, Scene& scene, unsigned index) {
  EmitterOptions o;
  o.position = r.vector("position", o.position);
  o.radius = r.number("radius", o.radius, Range::nonNegative);
  o.rate = r.requiredNumber("rate", Range::nonNegative);
  if (o.rate > 1e6) r.fail(*r.node("rate"), "rate: at most 10^6 particles per second");
  o.lifetime = r.requiredNumber("lifetime", Range::positive);
  o.velocity = r.vector("velocity", o.velocity);
  o.spread = r.number("spread", o.spread, Range::nonNegative);
  o.mass = r.number("mass", o.mass, Range::positive);
  o.seed = static_cast<unsigned>(r.whole("seed", static_cast<int>(index), 0));
  located(r, [&] { scene.emitters.emplace_back(o); });
}

MotionPath readMotion(TableReader& sphere, const Vec3& center) {
  const toml::table* t = sphere.table("motion");
  if (!t) return MotionPath::fixed(center);
  TableReader r(*t, sphere.context() + ".motion", sphere.source());
  const std::string type = r.requiredText("type");
  MotionPath path;
  if (type == "fixed") {
    path = MotionPath::fixed(center);
  } else if (type == "oscillate") {
    const Vec3 amplitude = r.requiredVector("amplitude");
    const double period = r.requiredNumber("period", Range::positive);
    const double phase = r.number("phase", 0);
    path = MotionPath::oscillate(center, amplitude, period, phase);
  } else if (type == "swing") {
    const Vec3 pivot = r.requiredVector("pivot");
    const double length = r.requiredNumber("length", Range::positive);
    const double angle = r.requiredNumber("angle") * kDegrees;
    const double period = r.requiredNumber("period", Range::positive);
    const Vec3 direction = r.vector("direction", Vec3(1, 0, 0));
    located(r, [&] { path = MotionPath::swing(pivot, length, angle, period, direction); });
  } else {
    r.failHere("type: expected \"fixed\", \"oscillate\" or \"swing\", got \"" + type + "\"");
  }
  r.finish();
  return path;
}

void readCollider(TableReader& r, Scene& scene) {
  const std::string type = r.requiredText("type");
  ContactMaterial m;
  m.restitution = r.number("restitution", m.restitution, Range::unit);
  m.friction = r.number("friction", m.friction, Range::nonNegative);
  if (type == "plane") {
    const Vec3 point = r.vector("point", Vec3::Zero());
    const Vec3 normal = r.vector("normal", Vec3(0, 1, 0));
    if (normal.norm() == 0) r.failHere("normal: must not be the zero vector");
    scene.colliders.add(std::make_unique<PlaneCollider>(point, normal, m));
  } else if (type == "sphere") {
    const double radius = r.requiredNumber("radius", Range::positive);
    const Vec3 center = r.vector("center", Vec3::Zero());
    MotionPath path = readMotion(r, center);
    scene.colliders.add(std::make_unique<SphereCollider>(std::move(path), radius, m));
  } else {
    r.failHere("type: expected \"plane\" or \"sphere\", got \"" + type + "\"");
  }
}

// Forces, one reader per table. The table of readers is the one list of force tables: the
// loader reads them from it, and a [circle] (no particles) refuses every one of them.
void readGravity(TableReader& r, ParticleSystem& system) {
  const Vec3 g = r.vector("acceleration", Vec3(0, -9.81, 0));
  if (r.boolean("enabled", true)) system.addForce(std::make_unique<Gravity>(g));
}

void readDrag(TableReader& r, ParticleSystem& system) {
  const double c = r.number("coefficient", 0, Range::nonNegative);
  if (c > 0) system.addForce(std::make_unique<ViscousDrag>(c));
}

void readBuoyancy(TableReader& r, ParticleSystem& system) {
  const Vec3 lift = r.requiredVector("acceleration");
  system.addForce(std::make_unique<Gravity>(lift, "buoyancy"));
}

void readTurbulence(TableReader& r, ParticleSystem& system) {
  const double speed = r.requiredNumber("speed", Range::nonNegative);
  const double scale = r.number("scale", 0.5, Range::positive);
  const double coefficient = r.number("coefficient", 0.01, Range::nonNegative);
  const int modes = r.whole("modes", 8, 1, 256);
  const double period = r.number("period", 2, Range::positive);
  const int seed = r.whole("seed", 1, 0);
  system.addForce(std::make_unique<Turbulence>(
      CurlNoise(speed, scale, modes, period, static_cast<unsigned>(seed)), coefficient));
}

void readWind(TableReader& r, ParticleSystem& system) {
  WindField wind;
  wind.velocity = r.vector("velocity", wind.velocity);
  wind.gustAmplitude = r.number("gust_amplitude", wind.gustAmplitude, Range::nonNegative);
  wind.gustPeriod = r.number("gust_period", wind.gustPeriod, Range::positive);
  wind.gustWavelength = r.number("gust_wavelength", wind.gustWavelength, Range::positive);
  Aerodynamics::Coefficients c;
  c.density = r.number("density", c.density, Range::positive);
  c.drag = r.number("drag_coefficient", c.drag, Range::nonNegative);
  c.lift = r.number("lift_coefficient", c.lift, Range::nonNegative);
  if (system.triangles().empty()) {
    r.failHere("acts on cloth triangles, but the scene has no [[cloth]]");
  }
  system.addForce(std::make_unique<Aerodynamics>(system.triangles(), wind, c));
}

/// What the arrays of tables ([[string]], ..., [[collider]]) add, in the order they are read;
/// `index` counts the tables of one array from 1 (an emitter's default seed).
struct BodyReader {
  const char* table;
  void (*read)(TableReader&, Scene&, ParticleSystem&, unsigned index);
};

constexpr BodyReader kBodyReaders[] = {
    {"string", [](TableReader& r, Scene&, ParticleSystem& p, unsigned) { readString(r, p); }},
    {"pendulum", [](TableReader& r, Scene&, ParticleSystem& p, unsigned) { readPendulum(r, p); }},
    {"cloth", [](TableReader& r, Scene&, ParticleSystem& p, unsigned) { readCloth(r, p); }},
    {"points", [](TableReader& r, Scene&, ParticleSystem& p, unsigned) { readPoints(r, p); }},
    {"emitter",
     [](TableReader& r, Scene& s, ParticleSystem&, unsigned i) { readEmitter(r, s, i); }},
    {"collider", [](TableReader& r, Scene& s, ParticleSystem&, unsigned) { readCollider(r, s); }},
};

struct ForceReader {
  const char* table;
  void (*read)(TableReader&, ParticleSystem&);
};

/// In the order the forces are added. Gravity is on unless [gravity] says otherwise.
constexpr ForceReader kForceReaders[] = {
    {"gravity", readGravity},       {"drag", readDrag}, {"buoyancy", readBuoyancy},
    {"turbulence", readTurbulence}, {"wind", readWind},
};

void readForces(TableReader& root, ParticleSystem& system) {
  for (const ForceReader& force : kForceReaders) {
    if (const toml::table* t = root.table(force.table)) {
      TableReader r(*t, std::string("[").append(force.table).append("]"), root.source());
      force.read(r, system);
      r.finish();
    } else if (std::string_view(force.table) == "gravity") {
      system.addForce(std::make_unique<Gravity>(Vec3(0, -9.81, 0)));
    }
  }
}

/// [camera]: where the renderer and the viewer look from and at, instead of framing the scene.
void readCamera(TableReader& root, Scene& scene) {
  const toml::table* t = root.table("camera");
  if (!t) return;
  TableReader r(*t, "[camera]", root.source());
  SceneCamera camera;
  camera.position = r.requiredVector("position");
  camera.target = r.requiredVector("target");
  camera.fov = r.number("fov", camera.fov, Range::positive);
  if (camera.fov >= 180) {
    r.fail(*r.node("fov"), "fov: expected degrees in (0, 180), got " + formatNumber(camera.fov));
  }
  if (camera.position == camera.target) {
    r.fail(*r.node("position"),
           "position: must differ from target (the camera looks from position at target)");
  }
  r.finish();
  scene.camera = camera;
}

Scene build(const toml::table& document, const std::string& source) {
  Scene scene;
  scene.source = source;
  TableReader root(document, "the scene", source);
  readSimulation(root, scene);
  readOutput(root, scene);
  readCamera(root, scene);

  if (const toml::table* t = root.table("circle")) {
    TableReader r(*t, "[circle]", source);
    const double radius = r.number("radius", 1, Range::positive);
    r.finish();
    std::vector<std::string_view> others;
    for (const BodyReader& body : kBodyReaders)
      others.push_back(body.table);
    for (const ForceReader& force : kForceReaders)
      others.push_back(force.table);
    for (std::string_view other : others) {
      if (root.has(other)) {
        root.fail(*document.get(other),
                  "[circle] is not a particle system: it cannot have [" + std::string(other) + "]");
      }
    }
    scene.system = std::make_unique<CircleSystem>(radius);
    root.finish();
    return scene;
  }

  auto particles = std::make_unique<ParticleSystem>();
  for (const BodyReader& body : kBodyReaders) {
    forEachTable(root, body.table,
                 [&](TableReader& r, unsigned index) { body.read(r, scene, *particles, index); });
  }
  readForces(root, *particles);
  root.finish();
  if (particles->particleCount() == 0 && scene.emitters.empty()) {
    throw SceneError(source, 0, 0,
                     "the scene has no particles: add a [[string]], [[cloth]], [[pendulum]], "
                     "[[points]] or [[emitter]], or a [circle]");
  }
  scene.particles = particles.get();
  scene.system = std::move(particles);
  return scene;
}

}  // namespace

Scene parseScene(std::string_view text, std::string_view sourceName) {
  toml::table document;
  try {
    document = toml::parse(text, sourceName);
  } catch (const toml::parse_error& e) {
    const auto& begin = e.source().begin;
    throw SceneError(std::string(sourceName), begin.line, begin.column,
                     std::string(e.description()));
  }
  return build(document, std::string(sourceName));
}

Scene loadScene(const std::filesystem::path& path) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) {
    throw SceneError(path.string(), 0, 0, "cannot read the scene file: no such file");
  }
  toml::table document;
  try {
    document = toml::parse_file(path.string());
  } catch (const toml::parse_error& e) {
    const auto& begin = e.source().begin;
    throw SceneError(path.string(), begin.line, begin.column, std::string(e.description()));
  }
  return build(document, path.string());
}

namespace detail {
/// For builtin_scenes.cpp: build from a table made in code.
Scene buildScene(const toml::table& document, const std::string& source) {
  return build(document, source);
}
}  // namespace detail

}  // namespace phase
