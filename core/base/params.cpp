#include "core/base/params.hpp"
#include "core/base/suggest.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/base/error.hpp"

namespace splat {

namespace {

std::string trim(const std::string& s) {
  size_t b = s.find_first_not_of(" \t");
  size_t e = s.find_last_not_of(" \t");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

// Splits on commas that are outside brackets and quotes.
std::vector<std::string> split_top_level(const std::string& s, const std::string& where) {
  std::vector<std::string> parts;
  int depth = 0;
  bool quoted = false;
  std::string cur;
  for (char c : s) {
    if (c == '"') quoted = !quoted;
    if (!quoted && (c == '[' || c == '{')) ++depth;
    if (!quoted && (c == ']' || c == '}')) --depth;
    if (depth < 0) usage_error(where, "unbalanced brackets in '{}'", s);
    if (c == ',' && depth == 0 && !quoted) {
      parts.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (depth != 0 || quoted) usage_error(where, "unbalanced brackets or quotes in '{}'", s);
  parts.push_back(cur);
  return parts;
}

Json parse_value(const std::string& text) {
  Json v = Json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (v.is_discarded()) return Json(text);
  return v;
}

}  // namespace

Spec Spec::parse(const std::string& text, const std::string& where) {
  Spec spec;
  spec.where = where;
  size_t colon = text.find(':');
  spec.name = trim(text.substr(0, colon));
  if (spec.name.empty()) usage_error(where, "empty name in '{}'", text);
  if (colon == std::string::npos) return spec;
  std::string rest = text.substr(colon + 1);
  if (trim(rest).empty()) return spec;
  for (const std::string& part : split_top_level(rest, where)) {
    size_t eq = part.find('=');
    if (eq == std::string::npos) usage_error(where, "'{}' in '{}' is not key=value", trim(part), text);
    std::string key = trim(part.substr(0, eq));
    if (key.empty()) usage_error(where, "empty key in '{}'", text);
    if (spec.values.count(key)) usage_error(where, "'{}' given twice in '{}'", key, text);
    spec.values[key] = parse_value(trim(part.substr(eq + 1)));
  }
  return spec;
}

std::string Spec::to_string() const {
  std::string s = name;
  char sep = ':';
  for (const auto& [k, v] : values) {
    s += sep + k + "=" +
         (v.is_string() ? v.get<std::string>()
                        : v.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
    sep = ',';
  }
  return s;
}

Params::Params(const Spec& spec, const std::vector<ParamInfo>& declared)
    : m_where(spec.where), m_name(spec.name) {
  for (const ParamInfo& p : declared) m_values[p.name] = p.default_value;
  for (const auto& [spec_key, v] : spec.values) {
    const std::string& key =
        spec_key;  // a plain reference: lambdas may not capture a structured binding in clang 14
    auto it =
        std::find_if(declared.begin(), declared.end(), [&](const ParamInfo& p) { return p.name == key; });
    if (it == declared.end()) {
      std::string valid;
      std::vector<std::string> names;
      for (const ParamInfo& p : declared)
        valid += (valid.empty() ? "" : ", ") + p.name, names.push_back(p.name);
      usage_error(m_where, "unknown parameter '{}' for '{}'{} (valid: {})", key, m_name,
                  did_you_mean(key, names), valid.empty() ? "none" : valid);
    }
    m_values[key] = v;
  }
}

const Json& Params::value(const std::string& key) const {
  auto it = m_values.find(key);
  if (it == m_values.end()) throw std::logic_error("parameter '" + key + "' was not declared");
  return it->second;
}

std::string Params::place(const std::string& key) const {
  return fmt::format("'{}' of '{}'", key, m_name);
}

double Params::number(const std::string& key) const {
  const Json& v = value(key);
  if (!v.is_number())
    usage_error(m_where, "{} must be a number, got {}", place(key),
                v.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  double d = v.get<double>();
  if (!std::isfinite(d)) usage_error(m_where, "{} must be finite", place(key));
  return d;
}

namespace {
thread_local ParamProbe* t_probe = nullptr;
}

ParamProbe::ParamProbe() : m_outer(t_probe) {
  t_probe = this;
}
ParamProbe::~ParamProbe() {
  t_probe = m_outer;
}

double Params::number_in(const std::string& key, double lo, double hi) const {
  if (t_probe) t_probe->found[key] = {{"range", {lo, hi}}};
  double d = number(key);
  if (d < lo || d > hi) usage_error(m_where, "{} = {} is out of range [{}, {}]", place(key), d, lo, hi);
  return d;
}

int Params::integer_in(const std::string& key, int lo, int hi) const {
  if (t_probe) t_probe->found[key] = {{"range", {lo, hi}}};
  const Json& v = value(key);
  if (!v.is_number_integer() && !(v.is_number() && std::floor(v.get<double>()) == v.get<double>()))
    usage_error(m_where, "{} must be a whole number, got {}", place(key),
                v.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  double d = v.get<double>();
  if (d < lo || d > hi) usage_error(m_where, "{} = {} is out of range [{}, {}]", place(key), d, lo, hi);
  return static_cast<int>(d);
}

bool Params::flag(const std::string& key) const {
  const Json& v = value(key);
  if (v.is_boolean()) return v.get<bool>();
  if (v.is_number_integer() && (v.get<int>() == 0 || v.get<int>() == 1)) return v.get<int>() == 1;
  usage_error(m_where, "{} must be true or false, got {}", place(key),
              v.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
}

std::string Params::text(const std::string& key) const {
  const Json& v = value(key);
  if (v.is_string()) return v.get<std::string>();
  return v.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

std::string Params::choice(const std::string& key, const std::vector<std::string>& choices) const {
  if (t_probe) t_probe->found[key] = {{"choices", choices}};
  std::string s = text(key);
  if (std::find(choices.begin(), choices.end(), s) == choices.end())
    usage_error(m_where, "{} = '{}' is not one of: {}{}", place(key), s, fmt::join(choices, ", "),
                did_you_mean(s, choices));
  return s;
}

std::vector<double> Params::numbers(const std::string& key, size_t n) const {
  const Json& v = value(key);
  std::vector<double> out;
  if (v.is_number()) {
    out.assign(n, v.get<double>());
  } else if (v.is_array() && v.size() == n &&
             std::all_of(v.begin(), v.end(), [](const Json& e) { return e.is_number(); })) {
    for (const Json& e : v) out.push_back(e.get<double>());
  } else {
    usage_error(m_where, "{} must be a number or a list of {} numbers, got {}", place(key), n,
                v.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  }
  for (double d : out)
    if (!std::isfinite(d)) usage_error(m_where, "{} must be finite", place(key));
  return out;
}

}  // namespace splat
