#include "console.hpp"

#include <csignal>
#include <cstdio>
#include <unistd.h>

namespace dosator::app {

namespace {
std::atomic<bool> stop_flag{false};
extern "C" void on_signal(int /*sig*/) {
  stop_flag.store(true);
}
} // namespace

bool progress_on_tty() {
  static const bool tty = ::isatty(STDERR_FILENO) != 0;
  return tty;
}

const char* progress_end() {
  return progress_on_tty() ? "   \r" : "\n";
}

std::string format_duration(double s) {
  char b[64];
  if (s < 120)
    std::snprintf(b, sizeof b, "%.0f s", s);
  else if (s < 7200)
    std::snprintf(b, sizeof b, "%.1f min", s / 60);
  else
    std::snprintf(b, sizeof b, "%.1f h", s / 3600);
  return b;
}

std::atomic<bool>& stop_requested() {
  return stop_flag;
}

void stop_on_signals() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}

} // namespace dosator::app
