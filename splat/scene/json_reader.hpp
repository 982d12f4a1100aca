#pragma once
/// Reads a JSON object once into typed values, each error naming the file and the JSON pointer
/// ("scenes/bunny.json:/objects/0/uv/source: ..."). Every key read is recorded; `finish()` makes
/// a key that nothing read an error, so a misspelt key never falls back to a default.

#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/geometry/linalg.hpp"

namespace splat {

class JsonReader {
 public:
  JsonReader(const nlohmann::json& value, std::string file, std::string pointer);

  bool has(const std::string& key) const;
  JsonReader child(const std::string& key) const;  ///< must exist and be an object
  std::vector<JsonReader> array_of_objects(const std::string& key) const;

  double number(const std::string& key, double fallback);
  int integer(const std::string& key, int fallback, int lo, int hi);
  std::string text(const std::string& key, const std::string& fallback);
  bool boolean(const std::string& key, bool fallback);
  std::string choice(const std::string& key, const std::string& fallback,
                     const std::vector<std::string>& choices);
  Vec3 vec3(const std::string& key, const Vec3& fallback);
  Vec2 vec2(const std::string& key, const Vec2& fallback);
  /// The raw value (recorded as read), for values handed on, e.g. to a registry.
  const nlohmann::json& raw(const std::string& key);
  /// Marks a key as read without reading it here (a child read by its own reader).
  void mark(const std::string& key);

  /// Errors on the first key that nothing read.
  void finish() const;
  std::string where(const std::string& key = "") const;
  const nlohmann::json& value() const { return m_value; }
  const std::string& file() const { return m_file; }

 private:
  const nlohmann::json& get(const std::string& key);
  const nlohmann::json& m_value;
  std::string m_file, m_pointer;
  std::set<std::string> m_read;
};

}  // namespace splat
