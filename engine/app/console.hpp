// What several subcommands share: the progress line, durations in words, and the stop flag that SIGINT and
// SIGTERM raise (a dose stops at the next step and writes a checkpoint; bed and step stop and write nothing),
// and the warning for a partial trace.
#pragma once
#include <atomic>
#include <string>

namespace dosator {
struct Trace;
}

namespace dosator::app {

// Progress lines: rewritten in place on a terminal; on a pipe or file (CI logs) one line every 30 s.
bool progress_on_tty();
// What ends a progress line: a carriage return on a terminal, a newline in a log.
const char* progress_end();

// "42 s", "3.5 min", "2.1 h".
std::string format_duration(double seconds);

// On stderr: "dosator COMMAND: warning: PATH is a partial trace ..." when the trace's number attribute
// `partial` is set (a dose that was interrupted and not yet resumed to its end).
void warn_if_partial(const Trace& trace, const std::string& path, const char* command);

// The check of every --threads option (CLI11's Validator signature): "" for an integer >= 0 (0: the OpenMP
// default), else the reason, which CLI11 reports as a usage error (exit 2).
std::string check_threads(std::string& value);

// Raised by SIGINT / SIGTERM once `stop_on_signals` has installed the handlers.
std::atomic<bool>& stop_requested();
void stop_on_signals();

} // namespace dosator::app
