#include "splat/scene/json_reader.hpp"
#include "core/base/suggest.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/base/error.hpp"

namespace splat {

JsonReader::JsonReader(const nlohmann::json& value, std::string file, std::string pointer)
    : m_value(value), m_file(std::move(file)), m_pointer(std::move(pointer)) {
  if (!m_value.is_object()) input_error(where(), "expected an object, got {}", m_value.type_name());
}

std::string JsonReader::where(const std::string& key) const {
  return m_file + ":" + (m_pointer.empty() && key.empty() ? "/" : m_pointer + (key.empty() ? "" : "/" + key));
}

bool JsonReader::has(const std::string& key) const {
  return m_value.contains(key);
}

const nlohmann::json& JsonReader::get(const std::string& key) {
  m_read.insert(key);
  return m_value.at(key);
}

void JsonReader::mark(const std::string& key) {
  m_read.insert(key);
}

JsonReader JsonReader::child(const std::string& key) const {
  if (!has(key)) input_error(where(key), "missing");
  return JsonReader(m_value.at(key), m_file, m_pointer + "/" + key);
}

std::vector<JsonReader> JsonReader::array_of_objects(const std::string& key) const {
  if (!has(key)) input_error(where(key), "missing");
  const auto& a = m_value.at(key);
  if (!a.is_array()) input_error(where(key), "expected an array, got {}", a.type_name());
  std::vector<JsonReader> out;
  for (size_t i = 0; i < a.size(); ++i)
    out.emplace_back(a[i], m_file, m_pointer + "/" + key + "/" + std::to_string(i));
  return out;
}

double JsonReader::number(const std::string& key, double fallback) {
  if (!has(key)) return fallback;
  const auto& v = get(key);
  if (!v.is_number())
    input_error(where(key), "expected a number, got {}",
                v.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  const double d = v.get<double>();
  if (!std::isfinite(d)) input_error(where(key), "must be finite");
  return d;
}

int JsonReader::integer(const std::string& key, int fallback, int lo, int hi) {
  if (!has(key)) return fallback;
  const auto& v = get(key);
  if (!v.is_number() || v.get<double>() != std::floor(v.get<double>()))
    input_error(where(key), "expected a whole number, got {}",
                v.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  const double d = v.get<double>();
  if (d < lo || d > hi) input_error(where(key), "{} is outside [{}, {}]", d, lo, hi);
  return static_cast<int>(d);
}

std::string JsonReader::text(const std::string& key, const std::string& fallback) {
  if (!has(key)) return fallback;
  const auto& v = get(key);
  if (!v.is_string())
    input_error(where(key), "expected a string, got {}",
                v.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  return v.get<std::string>();
}

bool JsonReader::boolean(const std::string& key, bool fallback) {
  if (!has(key)) return fallback;
  const auto& v = get(key);
  if (!v.is_boolean())
    input_error(where(key), "expected true or false, got {}",
                v.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  return v.get<bool>();
}

std::string JsonReader::choice(const std::string& key, const std::string& fallback,
                               const std::vector<std::string>& choices) {
  const std::string s = text(key, fallback);
  if (std::find(choices.begin(), choices.end(), s) == choices.end())
    input_error(where(key), "unknown value \"{}\" ({}){}", s, fmt::join(choices, ", "),
                did_you_mean(s, choices));
  return s;
}

Vec3 JsonReader::vec3(const std::string& key, const Vec3& fallback) {
  if (!has(key)) return fallback;
  const auto& v = get(key);
  if (!v.is_array() || v.size() != 3 ||
      !std::all_of(v.begin(), v.end(), [](const auto& e) { return e.is_number(); }))
    input_error(where(key), "expected 3 numbers, got {}",
                v.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  Vec3 r(v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
  if (!r.allFinite()) input_error(where(key), "must be finite");
  return r;
}

Vec2 JsonReader::vec2(const std::string& key, const Vec2& fallback) {
  if (!has(key)) return fallback;
  const auto& v = get(key);
  if (v.is_number()) return Vec2(v.get<double>(), v.get<double>());
  if (!v.is_array() || v.size() != 2 ||
      !std::all_of(v.begin(), v.end(), [](const auto& e) { return e.is_number(); }))
    input_error(where(key), "expected 2 numbers, got {}",
                v.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  Vec2 r(v[0].get<double>(), v[1].get<double>());
  if (!r.allFinite()) input_error(where(key), "must be finite");
  return r;
}

const nlohmann::json& JsonReader::raw(const std::string& key) {
  return get(key);
}

void JsonReader::finish() const {
  for (const auto& [key, v] : m_value.items())
    if (!m_read.count(key))
      input_error(where(key), "unknown key \"{}\"{}", key,
                  did_you_mean(key, std::vector<std::string>(m_read.begin(), m_read.end())));
}

}  // namespace splat
