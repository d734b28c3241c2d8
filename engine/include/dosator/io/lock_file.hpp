// One writer per output (issue 14): an exclusive flock(2) on `<output>.lock`, held for as long as the
// OutputLock lives, so that a second process about to write the same output is refused at once, naming the
// first. The kernel drops a lock when its holder dies, even by SIGKILL, so a lock file left behind by a
// killed run is simply taken over by the next one; a clean end (the destructor) removes it.
//
// Creating the lock file is also the first write into the output's folder: a folder that is missing or not
// writable is reported before any work.
#pragma once
#include <filesystem>
#include <string>

namespace dosator {

class OutputLock {
public:
  // Locks `<output>.lock` (output's real path where it resolves, so that two names of one file share one
  // lock), writing this process's pid, host and start time into it for the message of a second writer.
  // InputError when another process holds the lock (naming it and the lock file) or when the folder is
  // missing or not writable (naming the folder and the reason); std::runtime_error for other failures.
  explicit OutputLock(const std::filesystem::path& output);
  // Removes the lock file, then releases the lock.
  ~OutputLock();
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;

  const std::filesystem::path& path() const { return path_; }

  // Removes `file.tmp.<pid>` (atomic_file.hpp) left beside `file` by writers that were killed. Call only
  // for files that every writer writes under this lock: then no other live process can own them.
  void remove_stale_temporaries(const std::filesystem::path& file) const;

private:
  std::filesystem::path path_;
  int fd_ = -1;
};

} // namespace dosator
