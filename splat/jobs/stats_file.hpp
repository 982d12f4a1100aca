#pragma once
/// A job's stats (timings and counters) as the JSON file --stats-json names.

#include <string>

#include <nlohmann/json.hpp>

namespace splat {

/// Writes `stats` to `path` (indented, invalid UTF-8 replaced), atomically; nothing when `path`
/// is empty.
void write_stats_file(const std::string& path, const nlohmann::json& stats);

}  // namespace splat
