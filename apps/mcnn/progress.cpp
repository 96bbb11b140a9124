#include "progress.hpp"

#include <csignal>

namespace mcnn::apps {

namespace {
std::atomic<bool> g_interrupted{false};
extern "C" void on_interrupt(int) { g_interrupted.store(true); }
}  // namespace

InterruptScope::InterruptScope() {
  g_interrupted.store(false);
  std::signal(SIGINT, on_interrupt);
}
InterruptScope::~InterruptScope() { std::signal(SIGINT, SIG_DFL); }
const std::atomic<bool>& InterruptScope::flag() { return g_interrupted; }

}  // namespace mcnn::apps
