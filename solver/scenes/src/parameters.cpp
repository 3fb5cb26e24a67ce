#include "sph/parameters.hpp"

#include <fmt/format.h>

#include <cmath>
#include <sstream>
#include <toml++/toml.h>

namespace sph {
namespace {

std::string join(const std::vector<std::string>& v, const char* sep) {
  std::string s;
  for (std::size_t k = 0; k < v.size(); ++k) {
    if (k) s.append(sep);
    s.append(v[k]);
  }
  return s;
}

std::string format_number(double x) {
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  if (std::isnan(x)) return "nan";
  std::string s = fmt::format("{}", x);  // shortest text that reads back to x
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};

std::string type_name(const ParamValue& v) {
  return std::visit(Overloaded{[](bool) { return "a boolean"; }, [](std::int64_t) { return "an integer"; },
                               [](double) { return "a number"; }, [](const std::string&) { return "a string"; },
                               [](const std::vector<double>&) { return "a list of numbers"; }},
                    v);
}

// A number, integer or real; nullopt for any other value.
std::optional<double> as_number(const ParamValue& v) {
  if (const auto* i = std::get_if<std::int64_t>(&v)) return static_cast<double>(*i);
  if (const auto* x = std::get_if<double>(&v)) return *x;
  return std::nullopt;
}

void check_number(const ParamSpec& s, double x, const std::string& shown) {
  const bool ok = (std::isfinite(x) || (s.allow_infinity && std::isinf(x))) &&
                  (!s.min || (s.min_inclusive ? x >= *s.min : x > *s.min)) &&
                  (!s.max || (s.max_inclusive ? x <= *s.max : x < *s.max));
  if (!ok) throw InputError(fmt::format("{}: expected {}, got {}", s.key, s.expected(), shown));
}

ParamValue convert(const ParamSpec& s, const RawValue& raw) {
  const ParamValue& v = raw.value;
  auto mismatch = [&]() {
    const std::string got = !raw.unsupported.empty() ? raw.unsupported
                            : raw.from_text          ? "'" + shown(raw.text) + "'"
                                                     : type_name(v);
    return InputError(fmt::format("{}: expected {}, got {}", s.key, s.expected(), got));
  };
  if (!raw.unsupported.empty()) throw mismatch();
  switch (s.type) {
    case ParamType::Boolean:
      if (!std::holds_alternative<bool>(v)) throw mismatch();
      return v;
    case ParamType::Integer: {
      if (!std::holds_alternative<std::int64_t>(v)) throw mismatch();
      const auto i = std::get<std::int64_t>(v);
      check_number(s, static_cast<double>(i), std::to_string(i));
      return v;
    }
    case ParamType::Real: {
      const std::optional<double> x = as_number(v);
      if (!x) throw mismatch();
      check_number(s, *x, format_number(*x));
      return *x;
    }
    case ParamType::String: {
      std::string text;
      if (const auto* t = std::get_if<std::string>(&v)) text = *t;
      else if (raw.from_text) text = raw.text;
      else throw mismatch();
      if (!s.choices.empty()) {
        bool found = false;
        for (const auto& c : s.choices) found = found || c == text;
        if (!found)
          throw InputError(
              fmt::format("{}: expected {}, got '{}'", s.key, s.expected(), shown(text)));
      }
      return text;
    }
    case ParamType::RealList: {
      if (!std::holds_alternative<std::vector<double>>(v)) throw mismatch();
      for (double x : std::get<std::vector<double>>(v)) check_number(s, x, format_number(x));
      return v;
    }
  }
  throw mismatch();
}

// What a TOML value is, for a message about a value no parameter takes.
std::string node_kind(const toml::node& node) {
  if (node.is_boolean()) return "a boolean";
  if (node.is_integer()) return "an integer";
  if (node.is_floating_point()) return "a number";
  if (node.is_string()) return "a string";
  if (node.is_date()) return "a date";
  if (node.is_time()) return "a time";
  if (node.is_date_time()) return "a date-time";
  if (node.is_table()) return "a table";
  if (const auto* a = node.as_array()) {
    if (a->empty()) return "an empty list";
    const std::string first = node_kind(*a->get(0));
    for (const auto& e : *a)
      if (node_kind(e) != first) return "a list of mixed values";
    if (first.rfind("a list", 0) == 0 || first == "an empty list") return "a list of lists";
    const auto space = first.find(' ');
    return "a list of " + first.substr(space + 1) + "s";
  }
  return "a value of an unknown type";
}

RawValue from_node(const toml::node& node) {
  RawValue r;
  if (auto b = node.as_boolean()) r.value = b->get();
  else if (auto i = node.as_integer()) r.value = static_cast<std::int64_t>(i->get());
  else if (auto f = node.as_floating_point()) r.value = f->get();
  else if (auto s = node.as_string()) r.value = s->get();
  else if (auto a = node.as_array()) {
    std::vector<double> xs;
    for (const auto& e : *a) {
      if (auto ei = e.as_integer()) xs.push_back(static_cast<double>(ei->get()));
      else if (auto ef = e.as_floating_point()) xs.push_back(ef->get());
      else {
        r.unsupported = node_kind(node);
        return r;
      }
    }
    r.value = xs;
  } else {
    r.unsupported = node_kind(node);
  }
  return r;
}

void flatten(const toml::table& t, const std::string& prefix, std::map<std::string, RawValue>& out) {
  for (const auto& [k, node] : t) {
    const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (auto sub = node.as_table()) flatten(*sub, key, out);
    else
      out[key] = from_node(node);
  }
}

}  // namespace

std::string escape_controls(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t k = 0; k < text.size(); ++k) {
    const auto c = static_cast<unsigned char>(text[k]);
    const bool nel = c == 0xc2 && k + 1 < text.size() && static_cast<unsigned char>(text[k + 1]) == 0x85;
    const bool separator = c == 0xe2 && k + 2 < text.size() && static_cast<unsigned char>(text[k + 1]) == 0x80 &&
                           (static_cast<unsigned char>(text[k + 2]) & 0xfe) == 0xa8;  // U+2028, U+2029
    if (c == '\n') out += "\\n";
    else if (c == '\t') out += "\\t";
    else if (c < 0x20 || c == 0x7f) out += fmt::format("\\x{:02x}", c);
    else if (nel) {
      out += "\\u0085";
      ++k;
    } else if (separator) {
      out += fmt::format("\\u{:04x}", 0x2000 + (static_cast<unsigned char>(text[k + 2]) - 0x80));
      k += 2;
    } else out += static_cast<char>(c);
  }
  return out;
}

std::string shown(std::string_view text) {
  if (text.size() <= 80) return escape_controls(text);
  return escape_controls(text.substr(0, 60)) + fmt::format("... ({} characters)", text.size());
}

std::string scene_name_of(const RawValue& v) {
  if (const auto* text = std::get_if<std::string>(&v.value)) return *text;
  if (v.from_text) return v.text;
  throw InputError(fmt::format("scene: expected a scene name (a string), got {}",
                               v.unsupported.empty() ? type_name(v.value) : v.unsupported));
}

std::string format_value(const ParamValue& v) {
  return std::visit(
      Overloaded{[](bool b) -> std::string { return b ? "true" : "false"; },
                 [](std::int64_t i) { return std::to_string(i); }, [](double x) { return format_number(x); },
                 [](const std::string& text) {
                   std::ostringstream os;
                   os << toml::value<std::string>(text);
                   return os.str();
                 },
                 [](const std::vector<double>& list) {
                   std::vector<std::string> parts;
                   for (double x : list) parts.push_back(format_number(x));
                   return fmt::format("[{}]", join(parts, ", "));
                 }},
      v);
}

std::string ParamSpec::expected() const {
  auto range = [&](std::string base) {
    std::vector<std::string> parts;
    if (min) parts.push_back(fmt::format("{} {}", min_inclusive ? ">=" : ">", *min));
    if (max) parts.push_back(fmt::format("{} {}", max_inclusive ? "<=" : "<", *max));
    if (!parts.empty()) base = fmt::format("{} {}", base, join(parts, " and "));
    if (allow_infinity) base += " (or inf)";
    return base;
  };
  switch (type) {
    case ParamType::Boolean: return "true or false";
    case ParamType::Integer: return range("an integer");
    case ParamType::Real: return range("a number");
    case ParamType::String:
      return choices.empty() ? std::string("a string") : fmt::format("one of {}", join(choices, ", "));
    case ParamType::RealList: return range("a list of numbers");
  }
  return "?";
}

ParamSpec& ParameterSchema::add(ParamSpec spec) {
  if (find(spec.key)) throw std::logic_error("duplicate parameter " + spec.key);
  specs_.push_back(std::move(spec));
  return specs_.back();
}

namespace {
ParamSpec make_spec(std::string key, ParamType type, ParamValue def, std::string unit, std::string help) {
  ParamSpec s;
  s.key = std::move(key);
  s.type = type;
  s.default_value = std::move(def);
  s.unit = std::move(unit);
  s.help = std::move(help);
  return s;
}
}  // namespace

ParamSpec& ParameterSchema::real(std::string key, double def, std::string unit, std::string help) {
  return add(make_spec(std::move(key), ParamType::Real, def, std::move(unit), std::move(help)));
}
ParamSpec& ParameterSchema::integer(std::string key, std::int64_t def, std::string unit,
                                    std::string help) {
  return add(make_spec(std::move(key), ParamType::Integer, def, std::move(unit), std::move(help)));
}
ParamSpec& ParameterSchema::boolean(std::string key, bool def, std::string help) {
  return add(make_spec(std::move(key), ParamType::Boolean, def, "-", std::move(help)));
}
ParamSpec& ParameterSchema::choice(std::string key, std::string def,
                                   std::vector<std::string> choices, std::string help) {
  ParamSpec& s = add(make_spec(std::move(key), ParamType::String, std::move(def), "-", std::move(help)));
  s.choices = std::move(choices);
  return s;
}
ParamSpec& ParameterSchema::reals(std::string key, std::vector<double> def, std::string unit,
                                  std::string help) {
  return add(make_spec(std::move(key), ParamType::RealList, std::move(def), std::move(unit), std::move(help)));
}
ParamSpec& ParameterSchema::string(std::string key, std::string def, std::string help) {
  return add(make_spec(std::move(key), ParamType::String, std::move(def), "-", std::move(help)));
}

const ParamSpec* ParameterSchema::find(const std::string& key) const {
  for (const auto& s : specs_)
    if (s.key == key) return &s;
  return nullptr;
}

const ParamValue& ParameterSet::at(const std::string& key) const {
  auto it = values_.find(key);
  if (it == values_.end()) throw std::logic_error("parameter not declared: " + key);
  return it->second;
}
double ParameterSet::real(const std::string& key) const {
  return as_number(at(key)).value();
}
std::int64_t ParameterSet::integer(const std::string& key) const {
  return std::get<std::int64_t>(at(key));
}
bool ParameterSet::boolean(const std::string& key) const { return std::get<bool>(at(key)); }
const std::string& ParameterSet::string(const std::string& key) const {
  return std::get<std::string>(at(key));
}
const std::vector<double>& ParameterSet::reals(const std::string& key) const {
  return std::get<std::vector<double>>(at(key));
}

std::string ParameterSet::to_toml(const std::string& scene) const {
  // Top-level keys first, then one [table] per prefix, in key order.
  std::string top = "scene = " + format_value(scene) + "\n";
  std::map<std::string, std::string> tables;
  for (const auto& [key, value] : values_) {
    const auto dot = key.rfind('.');
    if (dot == std::string::npos) top += key + " = " + format_value(value) + "\n";
    else tables[key.substr(0, dot)] += key.substr(dot + 1) + " = " + format_value(value) + "\n";
  }
  for (const auto& [table, body] : tables) top += "\n[" + table + "]\n" + body;
  return top;
}

ParameterSet resolve_parameters(const ParameterSchema& schema, const std::string& scene,
                                const std::map<std::string, RawValue>& input) {
  for (const auto& [key, raw] : input) {
    if (key == "scene") continue;
    if (!schema.find(key))
      throw InputError(fmt::format("{}: unknown key for scene '{}' (see `sph list {}`)", shown(key),
                                   scene, scene));
  }
  ParameterSet set;
  for (const auto& spec : schema.specs()) {
    auto it = input.find(spec.key);
    if (it != input.end()) set.set(spec.key, convert(spec, it->second));
    else if (spec.derived_default)
      set.set(spec.key, convert(spec, {spec.derived_default(set), "", false, ""}));
    else set.set(spec.key, spec.default_value);
  }
  return set;
}

std::map<std::string, RawValue> read_toml_file(const std::string& path) {
  toml::table t;
  try {
    t = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    const auto& where = e.source().begin;
    throw InputError(fmt::format("{}:{}:{}: TOML syntax error: {}", shown(path), where.line,
                                 where.column, shown(e.description())));
  }
  std::map<std::string, RawValue> out;
  flatten(t, "", out);
  return out;
}

std::pair<std::string, RawValue> parse_override(const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(fmt::format("--set: expected key=value, got '{}'", shown(assignment)));
  const std::string key = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  RawValue raw;
  raw.text = text;
  raw.from_text = true;
  raw.value = text;  // unless it is one TOML value: a bare string such as formulation=monaghan
  try {
    const toml::table t = toml::parse("v = " + text);
    const toml::node* node = t.get("v");
    // `1 \n w = 2` parses too, as two keys: only a text that is one value is one.
    if (t.size() == 1 && node) {
      const RawValue parsed = from_node(*node);
      // Not a value any parameter takes: the text itself (a string key may accept it).
      if (parsed.unsupported.empty()) raw.value = parsed.value;
    }
  } catch (const toml::parse_error&) {
  }
  return {key, raw};
}

}  // namespace sph
