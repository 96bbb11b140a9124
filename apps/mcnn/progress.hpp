#pragma once
// Helpers of long runs: the progress display (a bar on a terminal, one line per repetition
// otherwise) and Ctrl-C handling (a flag the runner polls, so finished files stay complete).

#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <functional>
#include <string>

namespace mcnn::apps {

/// A RunOptions::progress callback that prints "[####   ] done/total repetitions" on a tty (stderr),
/// else "LABEL repetition done/total done" lines.
inline std::function<void(int, int)> progress_printer(std::string label = {}) {
  const bool tty = ::isatty(STDERR_FILENO) != 0;
  if (!label.empty()) label += ": ";
  return [tty, label](int done, int total) {
    if (tty) {
      const int width = 30, filled = width * done / total;
      fmt::print(stderr, "\r{}[{}{}] {}/{} repetitions", label, std::string(static_cast<std::size_t>(filled), '#'),
                 std::string(static_cast<std::size_t>(width - filled), ' '), done, total);
      if (done == total) fmt::print(stderr, "\n");
    } else {
      fmt::print(stderr, "{}repetition {}/{} done\n", label, done, total);
    }
  };
}

/// While it lives, SIGINT (Ctrl-C), SIGTERM and SIGHUP set `flag()` instead of killing the program: the
/// runner then stops, writes the summary of what finished and removes its temporaries.
class InterruptScope {
 public:
  InterruptScope();
  ~InterruptScope();
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;
  static const std::atomic<bool>& flag();
};

}  // namespace mcnn::apps
