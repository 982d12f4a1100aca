#include "splat/jobs/stats_file.hpp"

#include "core/base/files.hpp"

namespace splat {

void write_stats_file(const std::string& path, const nlohmann::json& stats) {
  if (path.empty()) return;
  write_file_atomic(path, stats.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
}

}  // namespace splat
