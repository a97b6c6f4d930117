#include "study/yaml_study.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>
#include <yaml-cpp/yaml.h>

#include <cctype>
#include <charconv>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace flexgrip::study {

namespace {

bool bare_key(const std::string& k) {
  if (k.empty()) return false;
  for (char c : k)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-')) return false;
  return true;
}

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\')
      out += std::string("\\") + c;
    else if (c == '\n')
      out += "\\n";
    else if (c == '\t')
      out += "\\t";
    else if (u < 0x20 || u == 0x7f)
      out += fmt::format("\\u{:04x}", u);
    else
      out += c;
  }
  return out + "\"";
}

std::string key_text(const std::string& k) { return bare_key(k) ? k : quoted(k); }

int line_of(const YAML::Node& n) { return n.Mark().line + 1; }

/// A mapping key, which must be a scalar.
std::string key_of(const YAML::Node& k, const std::string& source, const std::string& where) {
  if (!k.IsScalar())
    throw std::invalid_argument(fmt::format("{}:{}: {}: a key must be a plain name, not a sequence or mapping", source, line_of(k),
                                            where.empty() ? "the study" : where));
  return k.Scalar();
}

class Writer {
 public:
  explicit Writer(std::string source) : source_(std::move(source)) {}

  void line(const std::string& text, int yaml_line) {
    out_ << text << "\n";
    lines_.push_back(yaml_line);
  }
  TranslatedStudy result() { return {out_.str(), lines_}; }

  /// A study holds a few hundred values; aliases can make a 1 KB document stand for billions
  /// (each *ref repeats a whole subtree), so the translation stops at this many.
  static constexpr long max_values = 100000;

  /// A value on one line: scalar, [array] or { inline table }.
  std::string inline_value(const YAML::Node& n, const std::string& key) {
    if (++values_ > max_values)
      throw std::invalid_argument(
          fmt::format("{}:{}: malformed YAML: {}: the document expands to more than {} values (aliases repeat "
                      "whole subtrees); a study holds a few hundred",
                      source_, line_of(n), key, max_values));
    switch (n.Type()) {
      case YAML::NodeType::Scalar:
        return scalar(n, key);
      case YAML::NodeType::Sequence: {
        std::string s = "[";
        for (std::size_t i = 0; i < n.size(); ++i) s += (i ? ", " : "") + inline_value(n[i], fmt::format("{}[{}]", key, i));
        return s + "]";
      }
      case YAML::NodeType::Map: {
        std::string s = "{ ";
        bool first = true;
        for (const auto& kv : n) {
          const std::string k = key_of(kv.first, source_, key);
          s += (first ? "" : ", ") + key_text(k) + " = " + inline_value(kv.second, key + "." + k);
          first = false;
        }
        return s + " }";
      }
      default:
        throw std::invalid_argument(fmt::format("{}:{}: {}: a null is not valid; give a value", source_, line_of(n), key));
    }
  }

 private:
  std::string scalar(const YAML::Node& n, const std::string& key) {
    const std::string v = n.Scalar();
    if (n.Tag() == "!") return quoted(v);  // quoted in the YAML: a string
    if (v == "~" || v == "null" || v == "Null" || v == "NULL")
      throw std::invalid_argument(fmt::format("{}:{}: {}: a null is not valid; give a value", source_, line_of(n), key));
    if (v == "true" || v == "false") return v;
    if (v == ".nan" || v == ".NaN" || v == ".NAN") return "nan";
    if (v == ".inf" || v == "+.inf" || v == ".Inf") return "inf";
    if (v == "-.inf" || v == "-.Inf") return "-inf";
    long long i = 0;
    if (auto [p, ec] = std::from_chars(v.data(), v.data() + v.size(), i); ec == std::errc() && p == v.data() + v.size()) return v;
    double d = 0.0;  // TOML floats need a digit on both sides of a point
    if (auto [p, ec] = std::from_chars(v.data(), v.data() + v.size(), d);
        ec == std::errc() && p == v.data() + v.size() && v.back() != '.' && v.front() != '.' && v.find(".e") == std::string::npos &&
        v.find(".E") == std::string::npos)
      return v;
    return quoted(v);
  }

  std::string source_;
  std::ostringstream out_;
  std::vector<int> lines_;
  long values_ = 0;
};

}  // namespace

bool is_yaml_path(const std::string& path) {
  const auto ends = [&](const std::string& e) { return path.size() >= e.size() && path.compare(path.size() - e.size(), e.size(), e) == 0; };
  return ends(".yaml") || ends(".yml");
}

namespace {

TranslatedStudy translate(std::string_view yaml, const std::string& source) {
  const YAML::Node root = YAML::Load(std::string(yaml));
  if (!root.IsMap())
    throw std::invalid_argument(source + ":1: malformed YAML: the study must be a mapping of tables ([study], [material], …)");
  Writer w(source);
  // keys with plain values first (TOML puts them before any table), then tables
  for (const auto& kv : root) {
    const YAML::Node& v = kv.second;
    const bool table = v.IsMap() || (v.IsSequence() && v.size() > 0 && v[0].IsMap());
    if (!table) {
      const std::string k = key_of(kv.first, source, "");
      w.line(key_text(k) + " = " + w.inline_value(v, k), line_of(kv.first));
    }
  }
  for (const auto& kv : root) {
    const std::string k = key_of(kv.first, source, "");
    const YAML::Node& v = kv.second;
    if (v.IsMap()) {
      w.line("[" + key_text(k) + "]", line_of(kv.first));
      for (const auto& e : v) {
        const std::string ek = key_of(e.first, source, k);
        w.line(key_text(ek) + " = " + w.inline_value(e.second, k + "." + ek), line_of(e.first));
      }
    } else if (v.IsSequence() && v.size() > 0 && v[0].IsMap()) {
      for (std::size_t i = 0; i < v.size(); ++i) {
        if (!v[i].IsMap())
          throw std::invalid_argument(
              fmt::format("{}:{}: {}[{}]: is not valid; every entry of {} must be a mapping", source, line_of(v[i]), k, i, k));
        w.line("[[" + key_text(k) + "]]", line_of(v[i]));
        for (const auto& e : v[i]) {
          const std::string ek = key_of(e.first, source, fmt::format("{}[{}]", k, i));
          w.line(key_text(ek) + " = " + w.inline_value(e.second, fmt::format("{}[{}].{}", k, i, ek)), line_of(e.first));
        }
      }
    }
  }
  return w.result();
}

}  // namespace

TranslatedStudy toml_from_yaml(std::string_view yaml, const std::string& source) {
  try {
    return translate(yaml, source);
  } catch (const YAML::Exception& e) {  // a parse error, or a node of a kind the study cannot hold
    throw std::invalid_argument(fmt::format("{}:{}: malformed YAML: {}", source, e.mark.line + 1, e.msg));
  }
}

namespace {

void emit(YAML::Emitter& y, const toml::node& n) {
  if (const auto* t = n.as_table()) {
    y << YAML::BeginMap;
    for (const auto& [k, v] : *t) {
      y << YAML::Key << std::string(k.str()) << YAML::Value;
      emit(y, v);
    }
    y << YAML::EndMap;
  } else if (const auto* a = n.as_array()) {
    bool flow = true;
    for (const auto& v : *a) flow = flow && !v.is_table();
    y << (flow ? YAML::Flow : YAML::Block) << YAML::BeginSeq;
    for (const auto& v : *a) emit(y, v);
    y << YAML::EndSeq;
  } else if (const auto* s = n.as_string()) {
    y << YAML::DoubleQuoted << s->get();
  } else if (const auto* i = n.as_integer()) {
    y << i->get();
  } else if (const auto* d = n.as_floating_point()) {
    const double v = d->get();
    y << (std::isnan(v) ? std::string(".nan") : std::isinf(v) ? std::string(v > 0 ? ".inf" : "-.inf") : fmt::format("{}", v));
  } else if (const auto* b = n.as_boolean()) {
    y << (b->get() ? "true" : "false");
  } else {
    throw std::invalid_argument("config --yaml: a TOML date or time has no place in a study");
  }
}

}  // namespace

std::string yaml_from_toml(std::string_view text) {
  const toml::table t = toml::parse(text);
  YAML::Emitter y;
  emit(y, t);
  return std::string(y.c_str()) + "\n";
}

}  // namespace flexgrip::study
