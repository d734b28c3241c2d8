#include "dosator/io/atomic_file.hpp"

#include "dosator/io/test_hooks.hpp"

#include "dosator/error.hpp"
#include "dosator/io/paths.hpp"

#include <csignal>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstring>
#include <fstream>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

namespace dosator {

namespace {

// fsync(2) on a file or a folder opened read-only. Folders on file systems that cannot sync them report
// EINVAL; there is nothing more we can do, so that is not an error.
void flush_to_disk(const std::filesystem::path& p, const std::filesystem::path& target, bool folder) {
  const int fd = ::open(p.c_str(), O_RDONLY | (folder ? O_DIRECTORY : 0) | O_CLOEXEC);
  if (fd < 0)
    throw std::runtime_error(target.string() + ": cannot open " + p.string() +
                             " to flush it: " + std::strerror(errno));
  const int status = ::fsync(fd);
  const int error = errno;
  ::close(fd);
  if (status != 0 && !(folder && error == EINVAL))
    throw std::runtime_error(target.string() + ": cannot flush " + p.string() +
                             " to disk: " + std::strerror(error));
}

// The file a write to `path` must replace: `path` itself, or the final target of the chain of symlinks it
// names (relative links resolved against their own folder), so that the link stays and its target is
// written. Loops are reported as the system reports them (ELOOP after 40 links).
std::filesystem::path final_target(const std::filesystem::path& path) {
  std::filesystem::path p = path;
  for (int links = 0; links < 40; ++links) {
    std::error_code ec;
    if (!std::filesystem::is_symlink(std::filesystem::symlink_status(p, ec))) return p;
    const std::filesystem::path next = std::filesystem::read_symlink(p, ec);
    if (ec)
      throw std::runtime_error(path.string() + ": cannot read the symlink " + p.string() + ": " +
                               ec.message());
    p = next.is_absolute() ? next : p.parent_path() / next;
  }
  throw std::runtime_error(path.string() + ": " + std::strerror(ELOOP));
}

// True for "<name>.tmp.<pid>" with a pid whose process no longer exists (kill(pid, 0) fails with ESRCH):
// the temporary of a run that was killed before it could remove it. A live process's is never touched.
bool is_stale_temporary(const std::string& entry, const std::string& prefix) {
  if (entry.size() <= prefix.size() || entry.compare(0, prefix.size(), prefix) != 0) return false;
  const char* first = entry.data() + prefix.size();
  const char* last = entry.data() + entry.size();
  long pid = 0;
  const auto [end, ec] = std::from_chars(first, last, pid);
  if (ec != std::errc{} || end != last || pid <= 0 || pid == ::getpid()) return false;
  return ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
}

// Names in `folder` ending in ".tmp.<digits>": listed once per folder and process (a folder of snapshots
// is written thousands of times), then consumed target by target.
std::vector<std::string>& temporaries_in(const std::filesystem::path& folder) {
  static std::map<std::string, std::vector<std::string>> listed;
  const auto [it, first_visit] = listed.try_emplace(std::filesystem::absolute(folder).lexically_normal());
  if (first_visit) {
    std::error_code ec;
    for (std::filesystem::directory_iterator d(folder, ec), end; !ec && d != end; d.increment(ec)) {
      const std::string name = d->path().filename().string();
      const std::size_t dot = name.rfind(".tmp.");
      if (dot != std::string::npos && dot + 5 < name.size() &&
          name.find_first_not_of("0123456789", dot + 5) == std::string::npos)
        it->second.push_back(name);
    }
  }
  return it->second;
}

void remove_stale_temporaries(const std::filesystem::path& target) {
  static std::mutex mutex;
  const std::lock_guard<std::mutex> lock(mutex);
  const std::filesystem::path folder = target.has_parent_path() ? target.parent_path() : ".";
  const std::string prefix = target.filename().string() + ".tmp.";
  std::vector<std::string>& names = temporaries_in(folder);
  std::erase_if(names, [&](const std::string& name) {
    if (!is_stale_temporary(name, prefix)) return false;
    std::error_code ignored;
    if (std::filesystem::is_regular_file(std::filesystem::symlink_status(folder / name, ignored)))
      std::filesystem::remove(folder / name, ignored);
    return true;
  });
}

} // namespace

void replace_file_atomically(const std::filesystem::path& path,
                             const std::function<void(const std::filesystem::path& temporary)>& fill) {
  const std::filesystem::path target = final_target(path);
  if (const std::string kind = non_regular_kind(target); !kind.empty())
    throw InputError(path.string() + ": the output exists and is " + kind +
                     ", not a regular file; it is "
                     "not replaced");
  remove_stale_temporaries(target);
  const std::filesystem::path tmp = target.string() + ".tmp." + std::to_string(::getpid());
  try {
    fill(tmp);
    // Data on disk before the rename makes it visible: a crash leaves the old file or the new one.
    flush_to_disk(tmp, path, false);
    test_kill_point("before-rename:" + path.filename().string()); // fault tests only (io/test_hooks.hpp)
    std::error_code ec;
    std::filesystem::rename(tmp, target, ec);
    if (ec) throw std::runtime_error(path.string() + ": cannot rename the temporary file: " + ec.message());
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored); // never leave a half-written temporary behind
    throw;
  }
  // The rename is an update of the folder: flushed too, so that it is not lost after a power failure.
  const std::filesystem::path folder = target.has_parent_path() ? target.parent_path() : ".";
  flush_to_disk(folder, path, true);
}

void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(std::ostream&)>& write) {
  replace_file_atomically(path, [&](const std::filesystem::path& tmp) {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(path.string() + ": cannot open " + tmp.string() + " for writing");
    write(out);
    out.close();
    if (!out) throw std::runtime_error(path.string() + ": write failed");
  });
}

} // namespace dosator
