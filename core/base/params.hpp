#pragma once
/// Typed parameters of a registry entry (a filter, a procedural texture), parsed once.
///
/// A SPEC string `name:key=value,key=value` (values are JSON where they parse as JSON, else
/// strings; commas inside brackets or quotes do not split) or a JSON object from a scene file
/// becomes a `Params`, checked against the entry's declared `ParamInfo` list: an unknown key is
/// an error that lists the valid ones, as in pbrt and Mitsuba, so a misspelt "raduis" never falls
/// back to a default.

#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace splat {

using Json = nlohmann::json;

/// One declared parameter: its name, default (which also fixes its type) and one line of help.
struct ParamInfo {
  std::string name;
  Json default_value;
  std::string help;
};

/// A registry name with its raw parameters, before they are checked against an entry.
struct Spec {
  std::string name;
  std::map<std::string, Json> values;
  std::string where;  ///< where the spec came from, for error messages ("--filter", "file:/ptr")

  static Spec parse(const std::string& text, const std::string& where);
  std::string to_string() const;
};

/// While one lives on a thread, the ranges and choices that Params getters check there are
/// recorded, by parameter: {"range": [lo, hi]} or {"choices": [...]}. Making an entry with its
/// defaults under a probe lists its parameters' ranges without declaring them twice.
class ParamProbe {
 public:
  ParamProbe();
  ~ParamProbe();
  ParamProbe(const ParamProbe&) = delete;
  ParamProbe& operator=(const ParamProbe&) = delete;
  std::map<std::string, Json> found;

 private:
  ParamProbe* m_outer;
};

/// Parameter values checked against a declaration list; every getter falls back to the default.
class Params {
 public:
  Params(const Spec& spec, const std::vector<ParamInfo>& declared);

  double number(const std::string& key) const;
  /// A number that must lie in [lo, hi].
  double number_in(const std::string& key, double lo, double hi) const;
  int integer_in(const std::string& key, int lo, int hi) const;
  bool flag(const std::string& key) const;
  std::string text(const std::string& key) const;
  /// A string that must be one of `choices`.
  std::string choice(const std::string& key, const std::vector<std::string>& choices) const;
  /// A list of exactly `n` numbers (a single number is repeated n times).
  std::vector<double> numbers(const std::string& key, size_t n) const;

  const std::string& where() const { return m_where; }

 private:
  const Json& value(const std::string& key) const;
  std::string place(const std::string& key) const;

  std::map<std::string, Json> m_values;
  std::string m_where;
  std::string m_name;
};

}  // namespace splat
