// Built-in systems by name: the table behind `phase run SYSTEM --set name=value`.
#include <cmath>
#include <functional>
#include <stdexcept>

#include "phase/particles/systems.hpp"
#include "phase/particles/systems/circle.hpp"
#include "phase/particles/systems/pendulum.hpp"
#include "phase/particles/systems/string.hpp"

namespace phase {
namespace {

/// Looks parameters up by name, falling back to the spec's defaults.
class ParameterReader {
 public:
  ParameterReader(const SystemSpec& spec, const Parameters& values) : spec_(spec), values_(values) {
    for (const auto& [name, value] : values) {
      bool known = false;
      for (const auto& p : spec.parameters)
        known = known || p.name == name;
      if (!known) {
        std::string valid;
        for (const auto& p : spec.parameters)
          valid += (valid.empty() ? "" : ", ") + p.name;
        throw std::invalid_argument("system '" + spec.name + "' has no parameter '" + name +
                                    "'; its parameters: " + (valid.empty() ? "none" : valid));
      }
      if (!std::isfinite(value)) {
        throw std::invalid_argument("parameter '" + name + "' must be finite");
      }
    }
  }

  double get(std::string_view name) const {
    if (auto it = values_.find(name); it != values_.end()) return it->second;
    for (const auto& p : spec_.parameters) {
      if (p.name == name) return p.defaultValue;
    }
    throw std::logic_error("parameter missing from spec");
  }
  double positive(std::string_view name) const { return require(name, get(name) > 0, "> 0"); }
  double nonNegative(std::string_view name) const { return require(name, get(name) >= 0, ">= 0"); }
  int count(std::string_view name, int least) const {
    const double v = get(name);
    require(name, v >= least && v == std::floor(v),
            ("a whole number >= " + std::to_string(least)).c_str());
    return static_cast<int>(v);
  }

 private:
  double require(std::string_view name, bool ok, const char* what) const {
    if (!ok) {
      throw std::invalid_argument(spec_.name + ": parameter '" + std::string(name) + "' must be " +
                                  what + ", got " + std::to_string(get(name)));
    }
    return get(name);
  }
  const SystemSpec& spec_;
  const Parameters& values_;
};

struct Builtin {
  SystemSpec spec;
  std::function<std::unique_ptr<PhysicalSystem>(const ParameterReader&)> build;
};

const std::vector<Builtin>& builtins() {
  static const std::vector<Builtin> all = [] {
    const StringOptions s;
    const PendulumOptions p;
    std::vector<Builtin> list;
    list.push_back({{"circle",
                     "first-order test system f(x,y,z) = (-y, x, 0); exact solution a circle",
                     {{"radius", 1, "m, radius of the exact circle (> 0)"}}},
                    [](const ParameterReader& r) -> std::unique_ptr<PhysicalSystem> {
                      return std::make_unique<CircleSystem>(r.positive("radius"));
                    }});
    list.push_back({{"pendulum",
                     "one particle on a stiff spring to a fixed pivot, under gravity",
                     {{"mass", p.mass, "kg (> 0)"},
                      {"stiffness", p.stiffness, "N/m of the spring (> 0)"},
                      {"damping", p.damping, "N s/m along the spring (>= 0)"},
                      {"drag", p.drag, "kg/s viscous drag (>= 0)"},
                      {"length", p.length, "m, rest length of the spring (> 0)"},
                      {"angle", p.angle, "degrees from the vertical at the start"}}},
                    [](const ParameterReader& r) -> std::unique_ptr<PhysicalSystem> {
                      return makePendulum({r.positive("mass"), r.positive("stiffness"),
                                           r.nonNegative("damping"), r.nonNegative("drag"),
                                           r.positive("length"), r.get("angle")});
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
         [](const ParameterReader& r) -> std::unique_ptr<PhysicalSystem> {
           return makeString({r.count("particles", 2), r.positive("mass"), r.positive("stiffness"),
                              r.nonNegative("damping"), r.nonNegative("drag"), r.positive("length"),
                              r.get("angle")});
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

std::unique_ptr<PhysicalSystem> makeBuiltinSystem(std::string_view name,
                                                  const Parameters& parameters) {
  for (const auto& b : builtins()) {
    if (b.spec.name == name) return b.build(ParameterReader(b.spec, parameters));
  }
  std::string valid;
  for (const auto& b : builtins())
    valid += (valid.empty() ? "" : ", ") + b.spec.name;
  throw std::invalid_argument("unknown system '" + std::string(name) +
                              "'; valid systems: " + valid);
}

}  // namespace phase
