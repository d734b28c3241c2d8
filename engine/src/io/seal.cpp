#include "dosator/io/seal.hpp"

#include "dosator/io/digest.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string_view>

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

void seal_image(std::vector<unsigned char>& image) {
  if (image.size() < block_size ||
      std::any_of(image.begin(), image.begin() + block_size, [](unsigned char c) { return c != 0; }))
    throw std::invalid_argument("seal: the file image has no empty 512-byte user block");
  const std::uint64_t content_bytes = image.size() - block_size;
  const std::string body = seal_body(content_bytes, digest_bytes(image.data() + block_size, content_bytes));
  std::string text = body;
  text.append(seal_key).append(digest_bytes(body.data(), body.size()).hex()).append("\n");
  std::copy(text.begin(), text.end(), image.begin()); // 20 + 35 + 50 + 47 bytes: well inside the block
}

void write_bytes(const std::filesystem::path& path, const std::vector<unsigned char>& bytes,
                 const std::string& display) {
  auto fail = [&](int error) {
    throw std::runtime_error(display + ": cannot write " + path.string() + ": " + std::strerror(error));
  };
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) fail(errno);
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int error = n < 0 ? errno : ENOSPC; // write(2) returns 0 only when nothing more fits
      ::close(fd);
      fail(error);
    }
    done += static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0) fail(errno); // NFS and some file systems report a full disk only here
}

} // namespace dosator::seal
