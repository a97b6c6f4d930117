#pragma once
/// @file Reading a command's own table of the study file ([calibrate], [sweep], [optimize]) with
/// the study reader's messages: unknown keys listed, every problem one line "SOURCE:LINE: field: problem".

#include "errors/errors.hpp"
#include "study/study_document.hpp"
#include "study/units.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace flexgrip::study {

/// One table of a command's TOML ([calibrate], [sweep]) with the study reader's messages: "SOURCE:LINE: field: problem".
class Section {
 public:
  Section(const toml::table& t, std::string prefix, const std::string& source, const std::vector<std::string>& keys)
      : t_(t), prefix_(std::move(prefix)), source_(source) {
    for (auto&& [k, v] : t_)
      if (std::find(keys.begin(), keys.end(), k.str()) == keys.end()) {
        std::string known;
        for (const auto& u : keys) known += (known.empty() ? "" : ", ") + u;
        fail(&v, std::string(k.str()), "unknown key; known keys here: " + known);
      }
  }
  [[noreturn]] void fail(const toml::node* at, const std::string& key, const std::string& what) const {
    std::string where = source_;
    const toml::node* n = at ? at : &t_;
    if (n->source().begin.line > 0) where += ":" + std::to_string(n->source().begin.line);
    throw InputError(where + ": " + field(key) + ": " + what);
  }
  [[nodiscard]] std::string field(const std::string& key) const { return prefix_ + "." + key; }
  [[nodiscard]] const toml::node* find(const std::string& key) const { return t_.get(key); }
  [[nodiscard]] std::string string(const std::string& key, const std::optional<std::string>& fallback = std::nullopt) const {
    const toml::node* n = find(key);
    if (!n) {
      if (fallback) return *fallback;
      fail(nullptr, key, "missing; expected a string");
    }
    if (!n->is_string()) fail(n, key, "expected a string");
    return n->as_string()->get();
  }
  [[nodiscard]] double number(const std::string& key, double fallback) const {
    const toml::node* n = find(key);
    if (!n) return fallback;
    if (!n->is_number()) fail(n, key, "expected a number");
    return n->is_integer() ? static_cast<double>(n->as_integer()->get()) : n->as_floating_point()->get();
  }
  /// A value in `unit` of `dimension` (a quantity string in any unit of it), or a bare number
  /// when the free value is dimensionless.
  [[nodiscard]] std::optional<double> value_in(const std::string& key, const DocumentValue& like) const {
    const toml::node* n = find(key);
    if (!n) return std::nullopt;
    if (!like.dimension) {
      if (!n->is_number()) fail(n, key, "expected a number (the free value is dimensionless)");
      return n->is_integer() ? static_cast<double>(n->as_integer()->get()) : n->as_floating_point()->get();
    }
    const auto to = find_unit(like.unit);
    if (!n->is_string())
      fail(n, key, fmt::format("expected a {} with its unit, e.g. \"1 {}\"", dimension_name(*like.dimension), like.unit));
    try {
      return parse_quantity(n->as_string()->get(), *like.dimension, field(key)) / to->factor;
    } catch (const InputError& e) {
      fail(n, key, e.detail());
    }
  }
  /// This entry's `key` (canonical: hinges.3 read as hinges[3]) and its numeric value in `doc`;
  /// a key already in `seen` is refused as "… is `what` twice".
  [[nodiscard]] std::pair<std::string, DocumentValue> study_value(const ValueLookup& value_of, std::set<std::string>& seen,
                                                                  const std::string& what) const {
    const std::string key = canonical_key(string("key"));
    if (!seen.insert(key).second) fail(find("key"), "key", "\"" + key + "\" is " + what + " twice");
    try {
      return {key, value_of(key, field("key"))};
    } catch (const InputError& e) {
      fail(find("key"), "key", e.detail());
    }
  }
  [[nodiscard]] const toml::table& raw() const { return t_; }

 private:
  const toml::table& t_;
  std::string prefix_;
  const std::string& source_;
};

/// A command's TOML text parsed; malformed TOML is one line "SOURCE:LINE: malformed TOML: …".
inline toml::table parse_command_toml(const std::string& text, const std::string& source) {
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw InputError(source + ":" + std::to_string(e.source().begin.line) + ": malformed TOML: " + std::string(e.description()));
  }
}

/// Each entry of an array of tables `name` under `parent` (an array required).
inline std::vector<Section> entries(const Section& parent, const std::string& name, const std::string& source,
                                    const std::vector<std::string>& keys) {
  std::vector<Section> out;
  const toml::node* n = parent.find(name);
  if (!n) return out;
  const toml::array* a = n->as_array();
  if (!a || !a->is_array_of_tables()) parent.fail(n, name, "expected [[" + parent.field(name) + "]] tables");
  for (std::size_t i = 0; i < a->size(); ++i)
    out.emplace_back(*a->get(i)->as_table(), fmt::format("{}[{}]", parent.field(name), i + 1), source, keys);
  return out;
}

}  // namespace flexgrip::study
