#include "core/filters/sinc_tables.hpp"

#include <map>
#include <mutex>
#include <tuple>

#include "core/filters/filter_entry.hpp"

namespace splat {

std::vector<ParamInfo> sinc_params(bool with_rule) {
  std::vector<ParamInfo> p = {
      {"radius", 3, "lobes of the windowed sinc k (support |d| < radius sigma texels)"},
      {"window", "lanczos", "window of k: lanczos, hann, kaiser, none"},
      {"beta", 6.0, "Kaiser window shape (window=kaiser only)"},
  };
  if (with_rule)
    p.push_back({"footprint", "rows", "sigma from rows of |J| (consistent) or columns (Eq. 3 as printed)"});
  p.push_back(max_footprint_param());
  return p;
}

std::shared_ptr<const WindowedSinc> shared_sinc(const Params& p) {
  const double radius = p.number_in("radius", 0.5, 16);
  const Window window = parse_window(p.choice("window", {"lanczos", "hann", "kaiser", "none"}), p.where());
  const double beta = p.number_in("beta", 0, 40);
  static std::mutex mutex;
  static std::map<std::tuple<double, int, double>, std::shared_ptr<const WindowedSinc>> tables;
  const std::lock_guard<std::mutex> lock(mutex);
  auto& table = tables[{radius, static_cast<int>(window), window == Window::kaiser ? beta : 0.0}];
  if (!table) table = std::make_shared<WindowedSinc>(radius, window, beta);
  return table;
}

std::shared_ptr<const WindowedSinc> shared_lanczos3() {
  static const auto table = std::make_shared<const WindowedSinc>(3, Window::lanczos);
  return table;
}

}  // namespace splat
