// Checks on the files a command names, made before any work (issue 14): an output must not be one of the
// inputs (`export T --out T` would destroy T), an existing output must be a regular file (or a symlink to
// one: written through), an output's folder must exist, and an input that exists must be a regular file (a
// directory or a FIFO given as a configuration or a bed is refused instead of read as empty or blocked on).
#pragma once
#include <filesystem>
#include <string>
#include <vector>

namespace dosator {

// A path as the user gave it, with the option or argument that named it ("--out", "BED").
struct NamedPath {
  std::string option;
  std::filesystem::path path;
};

// True if `a` and `b` are the same file: the same device and inode when both exist (hard links and
// symlinks included), else the same weakly canonical absolute path.
bool same_file(const std::filesystem::path& a, const std::filesystem::path& b);

// "a directory", "a FIFO", "a character device", ... for a path that exists and is not a regular file
// (symlinks followed); "" for a regular file or a path that does not exist.
std::string non_regular_kind(const std::filesystem::path& p);

// InputError naming `what` and the path when `p` exists and is not a regular file. Uses stat(2), so a FIFO
// is refused without being opened (opening one blocks until a writer appears).
void require_regular_if_exists(const std::filesystem::path& p, const std::string& what);

// All the checks above, InputError (exit 2) naming the options and the file on the first that fails:
// every input that exists is a regular file; every output differs from every input and from every other
// output; an existing output file is a regular file; an output's folder exists, is a folder and can be
// written (access(2); a run that can write nothing at its end is refused at its start).
void check_files(const std::vector<NamedPath>& inputs, const std::vector<NamedPath>& outputs);

} // namespace dosator
