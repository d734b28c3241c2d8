// Child processes without a shell (issue 14): the program and its arguments go to posix_spawn as an argv
// list, so file names with quotes, spaces, ';' or '$(...)' reach the child as they are and run nothing.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

namespace dosator {

struct ChildOptions {
  std::filesystem::path output; // stdout and stderr to this file (created or truncated); empty: inherited
};

// Runs argv[0] (a path, or a name looked up in PATH) with argv and waits for it. Returns its exit status, or
// 128 + the signal number if a signal ended it (as a shell reports it). std::runtime_error naming the
// program when it cannot be started.
int run_child(const std::vector<std::string>& argv, const ChildOptions& options = {});

} // namespace dosator
