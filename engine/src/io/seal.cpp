#include "dosator/io/seal.hpp"

#include "dosator/io/digest.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string_view>
#include <utility>

namespace dosator::seal {

namespace {

constexpr std::string_view magic = "dosator-hdf5-seal 1\n";
constexpr std::string_view magic_name = "dosator-hdf5-seal "; // any version: a newer one is named as such
constexpr std::string_view length_key = "content-bytes ";
constexpr std::string_view content_key = "content-xxh3-128 ";
constexpr std::string_view seal_key = "seal-xxh3-128 ";
// The format signature of an HDF5 superblock (HDF5 File Format Specification, "Format Signature").
constexpr std::string_view hdf5_signature{"\x89HDF\r\n\x1a\n", 8};

// The text of the first three lines: what the seal digest covers.
std::string seal_body(std::uint64_t content_bytes, const Digest& content) {
  std::string body(magic);
  body.append(length_key).append(std::to_string(content_bytes)).append("\n");
  body.append(content_key).append(content.hex()).append("\n");
  return body;
}

// Reads the line starting at `at` that must be `key` followed by a value and '\n'; advances `at`.
std::optional<std::string> take_line(std::string_view block, std::size_t& at, std::string_view key) {
  if (block.substr(at, key.size()) != key) return std::nullopt;
  const std::size_t end = block.find('\n', at);
  if (end == std::string_view::npos) return std::nullopt;
  std::string value(block.substr(at + key.size(), end - at - key.size()));
  at = end + 1;
  return value;
}

struct Parsed {
  std::uint64_t content_bytes = 0;
  Digest content;
};

// The seal in `block` if its text is well-formed and its own digest matches, else the reason.
std::optional<Parsed> parse(std::string_view block, std::string& why) {
  std::size_t at = magic.size();
  const std::optional<std::string> length = take_line(block, at, length_key);
  const std::optional<std::string> content = take_line(block, at, content_key);
  const std::size_t body_end = at;
  const std::optional<std::string> own = take_line(block, at, seal_key);
  why = "damaged: integrity seal unreadable";
  if (!length || !content || !own || length->empty() || length->size() > 19 ||
      length->find_first_not_of("0123456789") != std::string::npos)
    return std::nullopt;
  Parsed p;
  try {
    p.content = Digest::from_hex(*content);
    if (Digest::from_hex(*own) != digest_bytes(block.data(), body_end)) {
      why = "damaged: integrity seal digest mismatch";
      return std::nullopt;
    }
  } catch (const std::invalid_argument&) {
    return std::nullopt;
  }
  if (block.substr(at).find_first_not_of('\0') != std::string_view::npos) {
    why = "damaged: bytes after the integrity seal (its padding must be zero)";
    return std::nullopt;
  }
  p.content_bytes = std::stoull(*length);
  return p;
}

// Compares the file's length and content with a parsed seal.
Verdict check_content(const std::filesystem::path& path, const Parsed& p) {
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) throw std::runtime_error(path.string() + ": cannot read its size: " + ec.message());
  const std::uintmax_t expected = block_size + p.content_bytes;
  if (size < expected)
    return {State::damaged,
            "truncated: " + std::to_string(size) + " bytes, the seal says " + std::to_string(expected)};
  if (size > expected)
    return {State::damaged, "damaged: " + std::to_string(size - expected) +
                                " bytes after the sealed content (the file was appended to)"};
  if (file_digest(path, block_size) != p.content) return {State::damaged, "damaged: content digest mismatch"};
  return {State::sealed, {}};
}

} // namespace

Verdict check(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path.string() + ": cannot open for reading: " + std::strerror(errno));
  std::array<char, 2 * block_size> head{};
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  if (in.bad()) throw std::runtime_error(path.string() + ": read error");
  const std::string_view got(head.data(), static_cast<std::size_t>(in.gcount()));
  if (got.substr(0, hdf5_signature.size()) == hdf5_signature)
    return {State::unsealed, "an HDF5 file without an integrity seal (written by another program, or by "
                             "dosator before seals); `dosator seal FILE` checks it and adds one"};
  const bool hdf5_after_block = got.size() >= block_size + hdf5_signature.size() &&
                                got.substr(block_size, hdf5_signature.size()) == hdf5_signature;
  const std::string_view block = got.substr(0, std::min(got.size(), block_size));
  if (block.substr(0, magic.size()) != magic) {
    if (block.substr(0, magic_name.size()) == magic_name && block.size() == block_size)
      return {State::damaged, "sealed in a format newer than this dosator reads ('" +
                                  std::string(block.substr(0, block.find('\n'))) + "'), or damaged"};
    if (hdf5_after_block) return {State::damaged, "damaged: integrity seal unreadable (magic line)"};
    return {State::foreign, "not an HDF5 file"};
  }
  if (block.size() < block_size)
    return {State::damaged, "truncated: " + std::to_string(block.size()) + " bytes, shorter than its seal"};
  std::string why;
  const std::optional<Parsed> p = parse(block, why);
  if (!p) return {State::damaged, why};
  return check_content(path, *p);
}

namespace {

// The 512-byte seal of `content_bytes` bytes with digest `content`: the text, NUL-padded to block_size.
std::string seal_block(std::uint64_t content_bytes, const Digest& content) {
  const std::string body = seal_body(content_bytes, content);
  std::string text = body;
  text.append(seal_key).append(digest_bytes(body.data(), body.size()).hex()).append("\n");
  text.resize(block_size, '\0'); // 20 + 35 + 50 + 47 bytes: well inside the block
  return text;
}

// pread(2)/pwrite(2) of exactly `n` bytes at `offset`, retrying short transfers and EINTR; false with errno
// set on failure (a short read at the end of the file: errno 0).
template <class Transfer, class Byte>
bool transfer_all(Transfer transfer, int fd, Byte* data, std::size_t n, off_t offset) {
  std::size_t done = 0;
  while (done < n) {
    const ssize_t got = transfer(fd, data + done, n - done, offset + static_cast<off_t>(done));
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) {
      if (got == 0) errno = 0;
      return false;
    }
    done += static_cast<std::size_t>(got);
  }
  return true;
}

// Closes the descriptor it owns on every path out (close() once explicitly to see its error).
struct FileDescriptor {
  int fd;
  explicit FileDescriptor(int f) : fd(f) {}
  FileDescriptor(const FileDescriptor&) = delete;
  FileDescriptor& operator=(const FileDescriptor&) = delete;
  ~FileDescriptor() {
    if (fd >= 0) ::close(fd);
  }
  int close() { return ::close(std::exchange(fd, -1)); }
};

} // namespace

void seal_file(const std::filesystem::path& path, const std::string& display) {
  auto fail = [&](const std::string& what, int error) {
    throw std::runtime_error(display + ": cannot " + what + " " + path.string() + ": " +
                             (error != 0 ? std::strerror(error) : "unexpected end of file"));
  };
  FileDescriptor fd(::open(path.c_str(), O_RDWR | O_CLOEXEC));
  if (fd.fd < 0) fail("seal", errno);
  std::array<char, block_size> block{};
  if (!transfer_all(::pread, fd.fd, block.data(), block.size(), 0)) fail("read the user block of", errno);
  if (std::any_of(block.begin(), block.end(), [](char c) { return c != 0; }))
    throw std::invalid_argument("seal: " + path.string() + " has no empty 512-byte user block");
  struct stat st {};
  if (::fstat(fd.fd, &st) != 0) fail("read the size of", errno);
  // The content is read back from the file in 1 MiB pieces (file_digest, digest.hpp): never held whole.
  const std::string text =
      seal_block(static_cast<std::uint64_t>(st.st_size) - block_size, file_digest(path, block_size));
  if (!transfer_all(::pwrite, fd.fd, text.data(), text.size(), 0)) fail("seal", errno);
  if (fd.close() != 0) fail("seal", errno); // NFS and some file systems report a full disk only here
}

} // namespace dosator::seal
