#pragma once
/// A progress line on stderr for work that takes longer than a second, only when stderr is a
/// terminal and not silenced: "render: 42%, 3.1 s, about 4.3 s left" (what is left estimated
/// from the rate so far). Ticks come from any thread.

#include <atomic>
#include <cstdio>
#include <string>

#include <unistd.h>

#include "core/base/files.hpp"

namespace splat {

class Progress {
 public:
  Progress(std::string label, size_t total, bool quiet)
      : m_label(std::move(label)), m_total(total), m_enabled(!quiet && ::isatty(STDERR_FILENO)) {}
  ~Progress() {
    if (m_shown) std::fprintf(stderr, "\r%s: done in %.1f s%24s\n", m_label.c_str(), m_clock.seconds(), "");
  }
  void tick() {
    const size_t done = ++m_done;
    if (!m_enabled) return;
    const double elapsed = m_clock.seconds();
    if (elapsed < 1.0) return;
    const int percent = static_cast<int>(100 * done / std::max<size_t>(1, m_total));
    int last = m_last.load();
    if (percent > last && m_last.compare_exchange_strong(last, percent)) {
      const double left =
          elapsed * static_cast<double>(m_total - std::min(done, m_total)) / static_cast<double>(done);
      std::fprintf(stderr, "\r%s: %3d%%, %.1f s, about %.1f s left   ", m_label.c_str(), percent, elapsed,
                   left);
      std::fflush(stderr);
      m_shown = true;
    }
  }

 private:
  std::string m_label;
  size_t m_total;
  bool m_enabled;
  std::atomic<size_t> m_done{0};
  std::atomic<int> m_last{-1};
  std::atomic<bool> m_shown{false};
  Stopwatch m_clock;
};

}  // namespace splat
