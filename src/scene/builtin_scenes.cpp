// The built-in systems: each is a small scene table filled in from the parameters and built by
// the scene loader, the same code path as a scene file.
#include "phase/scene/builtin_scenes.hpp"

#include <toml++/toml.h>
#include <cmath>
#include <functional>
#include <stdexcept>

#include "phase/particles/systems/pendulum.hpp"
#include "phase/particles/systems/string.hpp"
#include "phase/scene/scene_error.hpp"

namespace phase {
namespace detail {
Scene buildScene(const toml::table& document, const std::string& source);
}

namespace {

struct Builtin {
  SystemSpec spec;
  /// Fills in the scene table from the parameter values (all present, defaults included).
  std::function<toml::table(const Parameters&)> describe;
};

/// A whole number goes in as a TOML integer (a count must be one); anything else as a float.
toml::table group(const Parameters& values, std::initializer_list<const char*> keys) {
  toml::table t;
  for (const char* key : keys) {
    const double v = values.find(key)->second;
    if (v == std::floor(v) && std::abs(v) < 1e15) {
      t.insert(key, static_cast<std::int64_t>(v));
    } else {
      t.insert(key, v);
    }
  }
  return t;
}

toml::table withDrag(toml::table scene, double drag) {
  scene.insert("drag", toml::table{{"coefficient", drag}});
  return scene;
}

const std::vector<Builtin>& builtins() {
  static const std::vector<Builtin> all = [] {
    const StringOptions s;
    const PendulumOptions p;
    std::vector<Builtin> list;
    list.push_back({{"circle",
                     "first-order test system f(x,y,z) = (-y, x, 0); exact solution a circle",
                     {{"radius", 1, "m, radius of the exact circle (> 0)"}}},
                    [](const Parameters& v) {
                      return toml::table{{"circle", group(v, {"radius"})}};
                    }});
    list.push_back({{"pendulum",
                     "one particle on a stiff spring to a fixed pivot, under gravity",
                     {{"mass", p.mass, "kg (> 0)"},
                      {"stiffness", p.stiffness, "N/m of the spring (> 0)"},
                      {"damping", p.damping, "N s/m along the spring (>= 0)"},
                      {"drag", p.drag, "kg/s viscous drag (>= 0)"},
                      {"length", p.length, "m, rest length of the spring (> 0)"},
                      {"angle", p.angle, "degrees from the vertical at the start"}}},
                    [](const Parameters& v) {
                      toml::table scene{
                          {"pendulum", toml::array{group(v, {"mass", "stiffness", "damping",
                                                             "length", "angle"})}}};
                      return withDrag(std::move(scene), v.find("drag")->second);
                    }});
    list.push_back(
        {{"string",
          "the String demo: a chain of masses on springs, top end pinned, under gravity",
          {{"particles", static_cast<double>(s.particles),
            "masses, the pinned top included (>= 2)"},
           {"mass", s.mass, "kg per particle (> 0)"},
           {"stiffness", s.stiffness, "N/m per spring (> 0)"},
           {"damping", s.damping, "N s/m per spring (>= 0)"},
           {"drag", s.drag, "kg/s viscous drag per particle (>= 0)"},
           {"length", s.length, "m, total rest length (> 0)"},
           {"angle", s.angle, "degrees from the vertical at the start (90: horizontal)"}}},
         [](const Parameters& v) {
           toml::table scene{{"string", toml::array{group(v, {"particles", "mass", "stiffness",
                                                              "damping", "length", "angle"})}}};
           return withDrag(std::move(scene), v.find("drag")->second);
         }});
    return list;
  }();
  return all;
}

}  // namespace

const std::vector<SystemSpec>& builtinSystems() {
  static const std::vector<SystemSpec> specs = [] {
    std::vector<SystemSpec> all;
    for (const auto& b : builtins())
      all.push_back(b.spec);
    return all;
  }();
  return specs;
}

Scene builtinScene(std::string_view name, const Parameters& parameters) {
  const Builtin* builtin = nullptr;
  for (const auto& b : builtins()) {
    if (b.spec.name == name) builtin = &b;
  }
  if (!builtin) {
    std::string valid;
    for (const auto& b : builtins())
      valid += (valid.empty() ? "" : ", ") + b.spec.name;
    throw std::invalid_argument("unknown system '" + std::string(name) +
                                "'; valid systems: " + valid);
  }
  const SystemSpec& spec = builtin->spec;
  Parameters values;
  for (const auto& p : spec.parameters)
    values[p.name] = p.defaultValue;
  for (const auto& [key, value] : parameters) {
    if (!values.contains(key)) {
      std::string valid;
      for (const auto& p : spec.parameters)
        valid += (valid.empty() ? "" : ", ") + p.name;
      throw std::invalid_argument("system '" + spec.name + "' has no parameter '" + key +
                                  "'; its parameters: " + valid);
    }
    if (!std::isfinite(value)) {
      throw std::invalid_argument("parameter '" + key + "' must be finite");
    }
    values[key] = value;
  }
  try {
    return detail::buildScene(builtin->describe(values), "built-in " + spec.name);
  } catch (const SceneError& e) {
    throw std::invalid_argument(e.what());
  }
}

std::unique_ptr<PhysicalSystem> makeBuiltinSystem(std::string_view name,
                                                  const Parameters& parameters) {
  return builtinScene(name, parameters).system;
}

}  // namespace phase
