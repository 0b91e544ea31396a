#include "table_reader.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace phase::detail {
namespace {

const char* describe(Range range) {
  switch (range) {
    case Range::positive:
      return "a number > 0";
    case Range::nonNegative:
      return "a number >= 0";
    case Range::unit:
      return "a number in [0, 1]";
    case Range::any:
      break;
  }
  return "a finite number";
}

bool inRange(double v, Range range) {
  if (!std::isfinite(v)) return false;
  switch (range) {
    case Range::positive:
      return v > 0;
    case Range::nonNegative:
      return v >= 0;
    case Range::unit:
      return v >= 0 && v <= 1;
    case Range::any:
      break;
  }
  return true;
}

std::string show(const toml::node& node) {
  if (node.is_integer()) return std::to_string(*node.value<std::int64_t>());
  if (auto v = node.value<double>()) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.10g", *v);
    return buffer;
  }
  if (node.is_string()) {
    std::string quoted(1, '"');  // built by append: GCC 12 warns falsely (-Wrestrict) on "+"
    quoted.append(*node.value<std::string>()).push_back('"');
    return quoted;
  }
  if (node.is_boolean()) return *node.value<bool>() ? "true" : "false";
  if (node.is_array()) return "an array";
  if (node.is_table()) return "a table";
  return "a value of another type";
}

}  // namespace

TableReader::TableReader(const toml::table& table, std::string context, std::string source)
    : table_(table), context_(std::move(context)), source_(std::move(source)) {}

void TableReader::fail(const toml::node& at, const std::string& what) const {
  const auto& begin = at.source().begin;
  throw SceneError(source_, begin.line, begin.column, context_ + " " + what);
}

void TableReader::failHere(const std::string& what) const {
  fail(table_, what);
}

const toml::node* TableReader::find(std::string_view key) {
  const toml::node* node = table_.get(key);
  if (std::find(asked_.begin(), asked_.end(), key) == asked_.end()) asked_.emplace_back(key);
  if (node) read_.insert(std::string(key));
  return node;
}

double TableReader::checked(const toml::node& node, std::string_view key, Range range) const {
  const auto value = node.value<double>();
  if (!value || node.is_boolean()) {
    fail(node, std::string(key) + ": expected " + describe(range) + ", got " + show(node));
  }
  if (!inRange(*value, range)) {
    fail(node, std::string(key) + ": expected " + describe(range) + ", got " + show(node));
  }
  return *value;
}

double TableReader::number(std::string_view key, double fallback, Range range) {
  const toml::node* node = find(key);
  return node ? checked(*node, key, range) : fallback;
}

double TableReader::requiredNumber(std::string_view key, Range range) {
  const toml::node* node = find(key);
  if (!node) failHere("is missing the required key '" + std::string(key) + "'");
  return checked(*node, key, range);
}

int TableReader::whole(std::string_view key, int fallback, int least, int most) {
  const toml::node* node = find(key);
  if (!node) return fallback;
  // Only an integer is read as one: toml++ would convert a float, out of range for 1e39.
  const auto value = node->is_integer() ? node->value<std::int64_t>() : std::nullopt;
  if (!value || *value < least || *value > most) {
    fail(*node, std::string(key) + ": expected a whole number >= " + std::to_string(least) +
                    (most < 1'000'000 ? " and <= " + std::to_string(most) : std::string()) +
                    ", got " + show(*node));
  }
  return static_cast<int>(*value);
}

bool TableReader::boolean(std::string_view key, bool fallback) {
  const toml::node* node = find(key);
  if (!node) return fallback;
  if (!node->is_boolean()) {
    fail(*node, std::string(key) + ": expected true or false, got " + show(*node));
  }
  return *node->value<bool>();
}

std::string TableReader::text(std::string_view key, std::string fallback) {
  const toml::node* node = find(key);
  if (!node) return fallback;
  if (!node->is_string()) fail(*node, std::string(key) + ": expected a string, got " + show(*node));
  return *node->value<std::string>();
}

std::string TableReader::requiredText(std::string_view key) {
  if (!has(key)) failHere("is missing the required key '" + std::string(key) + "'");
  return text(key, "");
}

Vec3 TableReader::toVector(const toml::node& node, std::string_view key) const {
  const toml::array* a = node.as_array();
  if (!a || a->size() != 3) {
    fail(node, std::string(key) + ": expected an array of 3 numbers [x, y, z], got " + show(node));
  }
  Vec3 v;
  for (int i = 0; i < 3; ++i) {
    const toml::node& element = *a->get(static_cast<std::size_t>(i));
    const auto x = element.value<double>();
    if (!x || element.is_boolean() || !std::isfinite(*x)) {
      fail(element, std::string(key) + ": expected finite numbers, got " + show(element));
    }
    v[i] = *x;
  }
  return v;
}

Vec3 TableReader::vector(std::string_view key, const Vec3& fallback) {
  const toml::node* node = find(key);
  return node ? toVector(*node, key) : fallback;
}

Vec3 TableReader::requiredVector(std::string_view key) {
  const toml::node* node = find(key);
  if (!node) failHere("is missing the required key '" + std::string(key) + "'");
  return toVector(*node, key);
}

const toml::table* TableReader::table(std::string_view key) {
  const toml::node* node = find(key);
  if (!node) return nullptr;
  if (!node->is_table()) fail(*node, std::string(key) + ": expected a table, got " + show(*node));
  return node->as_table();
}

const toml::array* TableReader::array(std::string_view key) {
  const toml::node* node = find(key);
  if (!node) return nullptr;
  if (!node->is_array()) {
    fail(*node, std::string(key) + ": expected an array, got " + show(*node));
  }
  return node->as_array();
}

void TableReader::finish() const {
  for (auto&& [key, node] : table_) {
    if (read_.count(key.str()) == 0) {
      std::string known;
      for (const auto& k : asked_)
        known += (known.empty() ? "" : ", ") + k;
      const auto& begin = key.source().begin;
      throw SceneError(source_, begin.line, begin.column,
                       context_ + " has no " + (context_ == "the scene" ? "table or key" : "key") +
                           " '" + std::string(key.str()) +
                           "'; expected one of: " + (known.empty() ? "(none)" : known));
    }
  }
}

}  // namespace phase::detail
