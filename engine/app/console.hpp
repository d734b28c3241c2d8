// What several subcommands share: the progress line, durations in words, and the stop flag that SIGINT and
// SIGTERM raise (a dose stops at the next step and writes a checkpoint).
#pragma once
#include <atomic>
#include <string>

namespace dosator::app {

// Progress lines: rewritten in place on a terminal; on a pipe or file (CI logs) one line every 30 s.
bool progress_on_tty();
// What ends a progress line: a carriage return on a terminal, a newline in a log.
const char* progress_end();

// "42 s", "3.5 min", "2.1 h".
std::string format_duration(double seconds);

// Raised by SIGINT / SIGTERM once `stop_on_signals` has installed the handlers.
std::atomic<bool>& stop_requested();
void stop_on_signals();

} // namespace dosator::app
