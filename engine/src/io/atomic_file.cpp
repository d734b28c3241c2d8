#include "dosator/io/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>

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

} // namespace

void replace_file_atomically(const std::filesystem::path& path,
                             const std::function<void(const std::filesystem::path& temporary)>& fill) {
  const std::filesystem::path tmp = path.string() + ".tmp." + std::to_string(::getpid());
  try {
    fill(tmp);
    // Data on disk before the rename makes it visible: a crash leaves the old file or the new one.
    flush_to_disk(tmp, path, false);
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) throw std::runtime_error(path.string() + ": cannot rename the temporary file: " + ec.message());
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored); // never leave a half-written temporary behind
    throw;
  }
  // The rename is an update of the folder: flushed too, so that it is not lost after a power failure.
  const std::filesystem::path folder = path.has_parent_path() ? path.parent_path() : ".";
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
