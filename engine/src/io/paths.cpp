#include "dosator/io/paths.hpp"

#include "dosator/error.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace dosator {

namespace {

std::string kind_of(mode_t mode) {
  if (S_ISREG(mode)) return "";
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

std::filesystem::path absolute_canonical(const std::filesystem::path& p) {
  std::error_code ec;
  std::filesystem::path c = std::filesystem::weakly_canonical(std::filesystem::absolute(p), ec);
  return ec ? std::filesystem::absolute(p).lexically_normal() : c;
}

std::string quoted(const std::filesystem::path& p) {
  std::string s(1, '\'');
  s.append(p.string()).push_back('\'');
  return s;
}

void check_output(const NamedPath& out) {
  if (const std::string kind = non_regular_kind(out.path); !kind.empty())
    throw InputError(out.option + " " + quoted(out.path) + ": the output exists and is " + kind +
                     ", not a regular file; it is not replaced");
  const std::filesystem::path folder = absolute_canonical(out.path).parent_path();
  struct stat s {};
  if (::stat(folder.c_str(), &s) != 0)
    throw InputError(out.option + " " + quoted(out.path) + ": the folder " + quoted(folder) +
                     " cannot be used: " + std::strerror(errno));
  if (!S_ISDIR(s.st_mode))
    throw InputError(out.option + " " + quoted(out.path) + ": " + quoted(folder) + " is not a folder");
  if (::access(folder.c_str(), W_OK | X_OK) != 0)
    throw InputError(out.option + " " + quoted(out.path) + ": the folder " + quoted(folder) +
                     " cannot be written: " + std::strerror(errno));
}

} // namespace

bool same_file(const std::filesystem::path& a, const std::filesystem::path& b) {
  struct stat sa {
  }, sb{};
  if (::stat(a.c_str(), &sa) == 0 && ::stat(b.c_str(), &sb) == 0)
    return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
  return absolute_canonical(a) == absolute_canonical(b);
}

std::string non_regular_kind(const std::filesystem::path& p) {
  struct stat s {};
  if (::stat(p.c_str(), &s) != 0) return "";
  return kind_of(s.st_mode);
}

void require_regular_if_exists(const std::filesystem::path& p, const std::string& what) {
  if (const std::string kind = non_regular_kind(p); !kind.empty())
    throw InputError(p.string() + ": " + what + " is " + kind + ", not a regular file");
}

void check_files(const std::vector<NamedPath>& inputs, const std::vector<NamedPath>& outputs) {
  for (const NamedPath& in : inputs)
    require_regular_if_exists(in.path, "the input " + in.option);
  for (std::size_t k = 0; k < outputs.size(); ++k) {
    const NamedPath& out = outputs[k];
    for (const NamedPath& in : inputs)
      if (same_file(in.path, out.path))
        throw InputError(out.option + " " + quoted(out.path) + " is the same file as the input " + in.option +
                         " " + quoted(in.path) + ": writing it would destroy the input");
    for (std::size_t j = 0; j < k; ++j)
      if (same_file(outputs[j].path, out.path))
        throw InputError(out.option + " " + quoted(out.path) + " is the same file as the output " +
                         outputs[j].option + " " + quoted(outputs[j].path));
    check_output(out);
  }
}

} // namespace dosator
