#include "core/base/suggest.hpp"

#include <algorithm>
#include <cctype>

#include <fmt/format.h>

namespace splat {

int edit_distance(std::string_view a, std::string_view b) {
  const size_t n = a.size(), m = b.size();
  std::vector<std::vector<int>> d(n + 1, std::vector<int>(m + 1, 0));
  for (size_t i = 0; i <= n; ++i) d[i][0] = static_cast<int>(i);
  for (size_t j = 0; j <= m; ++j) d[0][j] = static_cast<int>(j);
  auto lower = [](char c) { return std::tolower(static_cast<unsigned char>(c)); };
  for (size_t i = 1; i <= n; ++i)
    for (size_t j = 1; j <= m; ++j) {
      const int cost = lower(a[i - 1]) == lower(b[j - 1]) ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && lower(a[i - 1]) == lower(b[j - 2]) && lower(a[i - 2]) == lower(b[j - 1]))
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[n][m];
}

std::string did_you_mean(std::string_view word, const std::vector<std::string>& choices) {
  const int limit = std::max<int>(1, static_cast<int>(word.size()) / 3);
  int best = limit + 1;
  std::vector<const std::string*> nearest;  // in the choices' order
  for (const std::string& c : choices) {
    const int d = edit_distance(word, c);
    if (d < best) best = d, nearest.clear();
    if (d == best) nearest.push_back(&c);
  }
  // Two as near are both named ("jsnc": jsinc or jinc); more would be a list, not a guess.
  if (nearest.empty() || nearest.size() > 2 || best == 0) return "";
  if (nearest.size() == 2) return fmt::format(", did you mean '{}' or '{}'?", *nearest[0], *nearest[1]);
  return fmt::format(", did you mean '{}'?", *nearest[0]);
}

}  // namespace splat
