#include "console.hpp"

#include "dosator/io/trace_file.hpp"

#include <charconv>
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

std::string check_threads(std::string& value) {
  long n = -1;
  const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), n);
  if (ec == std::errc{} && end == value.data() + value.size() && n >= 0 && n <= 1 << 20) return "";
  return value + ": must be a whole number >= 0 (0: the OpenMP default)";
}

void warn_if_partial(const Trace& trace, const std::string& path, const char* command) {
  const auto it = trace.number_attributes.find("partial");
  if (it == trace.number_attributes.end() || it->second == 0) return;
  std::fprintf(stderr,
               "dosator %s: warning: %s is a partial trace (its run was interrupted; `dosator dose ... "
               "--resume` completes it)\n",
               command, path.c_str());
}

std::atomic<bool>& stop_requested() {
  return stop_flag;
}

void stop_on_signals() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}

} // namespace dosator::app
