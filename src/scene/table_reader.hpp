#pragma once
// Private to src/scene: typed, range-checked reads from one TOML table, with every error
// located, and a final check that no key was left unread (a typo is an error, not a default).
#include <toml++/toml.h>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "phase/particles/particle_state.hpp"
#include "phase/scene/scene_error.hpp"

namespace phase::detail {

enum class Range { any, positive, nonNegative, unit };

class TableReader {
 public:
  /// `context` names the table in messages, e.g. "[[cloth]]".
  TableReader(const toml::table& table, std::string context, std::string source);

  double number(std::string_view key, double fallback, Range range = Range::any);
  double requiredNumber(std::string_view key, Range range = Range::any);
  /// A whole number in [least, most].
  int whole(std::string_view key, int fallback, int least, int most = 1'000'000);
  bool boolean(std::string_view key, bool fallback);
  std::string text(std::string_view key, std::string fallback);
  std::string requiredText(std::string_view key);
  Vec3 vector(std::string_view key, const Vec3& fallback);
  Vec3 requiredVector(std::string_view key);
  /// A sub-table, or nullptr when absent (an error when present but not a table).
  const toml::table* table(std::string_view key);
  /// An array, or nullptr when absent (an error when present but not an array).
  const toml::array* array(std::string_view key);
  bool has(std::string_view key) const { return table_.contains(key); }
  /// The node under `key` (already read), or nullptr.
  const toml::node* node(std::string_view key) const { return table_.get(key); }

  /// Throws SceneError for the first key that was never read.
  void finish() const;

  [[noreturn]] void fail(const toml::node& at, const std::string& what) const;
  [[noreturn]] void failHere(const std::string& what) const;
  const std::string& context() const { return context_; }
  const std::string& source() const { return source_; }

 private:
  const toml::node* find(std::string_view key);
  double checked(const toml::node& node, std::string_view key, Range range) const;
  Vec3 toVector(const toml::node& node, std::string_view key) const;

  const toml::table& table_;
  std::string context_;
  std::string source_;
  std::set<std::string, std::less<>> read_;
  std::vector<std::string> asked_;  // every key looked for, in order: the valid keys
};

}  // namespace phase::detail
