#include "progress.hpp"

#include <csignal>

namespace mcnn::apps {

namespace {
std::atomic<bool> g_interrupted{false};
extern "C" void on_interrupt(int) { g_interrupted.store(true); }
}  // namespace

namespace {
constexpr int kStopSignals[] = {SIGINT, SIGTERM, SIGHUP};  // Ctrl-C, kill, a closed terminal
}  // namespace

InterruptScope::InterruptScope() {
  g_interrupted.store(false);
  for (const int s : kStopSignals) std::signal(s, on_interrupt);
}
InterruptScope::~InterruptScope() {
  for (const int s : kStopSignals) std::signal(s, SIG_DFL);
}
const std::atomic<bool>& InterruptScope::flag() { return g_interrupted; }

}  // namespace mcnn::apps
