#include "dosator/io/lock_file.hpp"

#include "dosator/error.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <stdexcept>
#include <string>

namespace dosator {

namespace {

std::filesystem::path lock_path_of(const std::filesystem::path& output) {
  std::error_code ec;
  std::filesystem::path real = std::filesystem::weakly_canonical(std::filesystem::absolute(output), ec);
  if (ec) real = output;
  return real.string() + ".lock";
}

std::filesystem::path folder_of(const std::filesystem::path& file) {
  return file.has_parent_path() ? file.parent_path() : std::filesystem::path(".");
}

// The folder's own faults (missing, not writable, read-only) are the user's choice of output: exit 2.
[[noreturn]] void cannot_create(const std::filesystem::path& lock, int error) {
  const std::string message = "cannot write into the output folder " + folder_of(lock).string() +
                              " (creating " + lock.filename().string() + "): " + std::strerror(error);
  if (error == EACCES || error == EPERM || error == EROFS || error == ENOENT || error == ENOTDIR)
    throw InputError(message);
  throw std::runtime_error(message);
}

// "pid 4711 on host h, started 2024-05-01 12:00:00 UTC": what the holder wrote into the lock file.
std::string holder_of(int fd) {
  char buffer[512] = {};
  const ssize_t n = ::pread(fd, buffer, sizeof buffer - 1, 0);
  std::string text = n > 0 ? std::string(buffer, static_cast<std::size_t>(n)) : std::string();
  while (!text.empty() && (text.back() == '\n' || text.back() == ' '))
    text.pop_back();
  return text.empty() ? "a process that has not yet written its pid" : text;
}

std::string describe_this_process() {
  char host[256] = {};
  if (::gethostname(host, sizeof host - 1) != 0) std::strcpy(host, "unknown");
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  char when[32] = "unknown time";
  if (::gmtime_r(&now, &utc) != nullptr) std::strftime(when, sizeof when, "%Y-%m-%d %H:%M:%S UTC", &utc);
  return "pid " + std::to_string(::getpid()) + " on host " + host + ", started " + when + "\n";
}

// True if `fd` is still the file at `path` (a holder that ended may have removed it after we opened it).
bool still_linked(int fd, const std::filesystem::path& path) {
  struct stat open_file {};
  struct stat named {};
  return ::fstat(fd, &open_file) == 0 && ::stat(path.c_str(), &named) == 0 &&
         open_file.st_dev == named.st_dev && open_file.st_ino == named.st_ino;
}

} // namespace

OutputLock::OutputLock(const std::filesystem::path& output) : path_(lock_path_of(output)) {
  while (true) {
    fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) cannot_create(path_, errno);
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      const int error = errno;
      const std::string holder = error == EWOULDBLOCK ? holder_of(fd_) : std::string();
      ::close(fd_);
      fd_ = -1;
      if (error == EWOULDBLOCK)
        throw InputError(output.string() + " is being written by another dosator run (" + holder +
                         "; lock file " + path_.string() + "): wait for it to end, or choose another output");
      throw std::runtime_error(path_.string() + ": cannot lock: " + std::strerror(error));
    }
    if (still_linked(fd_, path_)) break;
    ::close(fd_); // we locked a file its holder removed at its end: take the one at the path now
  }
  const std::string me = describe_this_process();
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, me.data(), me.size(), 0) != static_cast<ssize_t>(me.size())) {
    const int error = errno;
    ::unlink(path_.c_str());
    ::close(fd_);
    cannot_create(path_, error);
  }
}

OutputLock::~OutputLock() {
  if (fd_ < 0) return;
  ::unlink(path_.c_str()); // before the release: a waiting writer then re-checks the path (still_linked)
  ::close(fd_);
}

void OutputLock::remove_stale_temporaries(const std::filesystem::path& file) const {
  const std::string prefix = file.filename().string() + ".tmp.";
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(folder_of(file), ec)) {
    const std::string name = entry.path().filename().string();
    if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) continue;
    if (name.find_first_not_of("0123456789", prefix.size()) != std::string::npos) continue;
    std::error_code ignored;
    std::filesystem::remove(entry.path(), ignored);
  }
}

} // namespace dosator
