#pragma once
// Scene parameters: a schema (key, type, default, unit, range, help) and the
// resolution of a TOML input plus `--set key=value` overrides against it.
// Every problem is an InputError whose message names the key and what was
// expected; the command turns it into exit code 2.

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace sph {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class ParamType { Boolean, Integer, Real, String, RealList };

using ParamValue = std::variant<bool, std::int64_t, double, std::string, std::vector<double>>;

class ParameterSet;

struct ParamSpec {
  std::string key;  // dotted for tables: "output.frame_interval"
  ParamType type = ParamType::Real;
  ParamValue default_value;
  std::string unit;  // "-" for dimensionless
  std::string help;
  std::optional<double> min, max;  // numeric range (for lists: every element)
  bool min_inclusive = true, max_inclusive = true;
  bool allow_infinity = false;
  std::vector<std::string> choices;  // for strings
  // A default computed from parameters declared before this one.
  std::function<ParamValue(const ParameterSet&)> derived_default;
  std::string derived_rule;  // how the derived default is computed, for `sph list`

  ParamSpec& above(double v) { min = v; min_inclusive = false; return *this; }
  ParamSpec& at_least(double v) { min = v; min_inclusive = true; return *this; }
  ParamSpec& below(double v) { max = v; max_inclusive = false; return *this; }
  ParamSpec& at_most(double v) { max = v; max_inclusive = true; return *this; }
  ParamSpec& infinity_allowed() { allow_infinity = true; return *this; }
  ParamSpec& derived(std::string rule, std::function<ParamValue(const ParameterSet&)> f) {
    derived_rule = std::move(rule);
    derived_default = std::move(f);
    return *this;
  }

  std::string expected() const;  // "a number > 0", "one of monaghan, colagrossi_landrini", ...
};

class ParameterSchema {
 public:
  ParamSpec& real(std::string key, double def, std::string unit, std::string help);
  ParamSpec& integer(std::string key, std::int64_t def, std::string unit, std::string help);
  ParamSpec& boolean(std::string key, bool def, std::string help);
  ParamSpec& choice(std::string key, std::string def, std::vector<std::string> choices,
                    std::string help);
  ParamSpec& reals(std::string key, std::vector<double> def, std::string unit, std::string help);
  ParamSpec& string(std::string key, std::string def, std::string help);

  const std::vector<ParamSpec>& specs() const { return specs_; }
  const ParamSpec* find(const std::string& key) const;

 private:
  ParamSpec& add(ParamSpec spec);
  std::vector<ParamSpec> specs_;
};

// A raw input value: from a TOML file or `--set` (text kept for string keys).
struct RawValue {
  ParamValue value;
  std::string text;       // as the user wrote it (for --set), used where a string is expected
  bool from_text = false;
  // A TOML value no parameter can take ("a list of strings", "a date"): refused,
  // with this description, when the key is checked against the schema.
  std::string unsupported;
};

// The scene a `scene = ...` value names; InputError if it is not a string.
std::string scene_name_of(const RawValue& v);

// Text on one line: control characters (\n, \x1b, ...) and the Unicode line
// separators U+0085, U+2028 and U+2029 escaped.
std::string escape_controls(std::string_view text);

// User text for a message: escape_controls(), and cut to its first 60 bytes
// (with the full length) when longer than 80.
std::string shown(std::string_view text);

class ParameterSet {
 public:
  double real(const std::string& key) const;
  std::int64_t integer(const std::string& key) const;
  bool boolean(const std::string& key) const;
  const std::string& string(const std::string& key) const;
  const std::vector<double>& reals(const std::string& key) const;
  bool has(const std::string& key) const { return values_.count(key) > 0; }
  const std::map<std::string, ParamValue>& values() const { return values_; }
  void set(const std::string& key, ParamValue v) { values_[key] = std::move(v); }

  // The resolved input as TOML text (nested tables for dotted keys), `scene` first.
  std::string to_toml(const std::string& scene) const;

 private:
  const ParamValue& at(const std::string& key) const;
  std::map<std::string, ParamValue> values_;
};

// Input: the flattened TOML file (dotted keys) and the overrides, applied in order.
ParameterSet resolve_parameters(const ParameterSchema& schema, const std::string& scene,
                                const std::map<std::string, RawValue>& input);

// Reads a TOML file into dotted keys. Throws InputError on a syntax error.
std::map<std::string, RawValue> read_toml_file(const std::string& path);
// Parses `key=value`; the value is read as a TOML value, or kept as text.
std::pair<std::string, RawValue> parse_override(const std::string& assignment);

std::string format_value(const ParamValue& v);

}  // namespace sph
