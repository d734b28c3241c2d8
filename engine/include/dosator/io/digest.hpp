// Content digests of files and byte ranges: XXH3-128 (xxHash 0.8, Debian libxxhash-dev, used header-only).
// XXH3 is not a cryptographic hash: it guards against damage (bit flips, truncation, a different file of the
// same name), not against a forger. Every single-bit and burst error of a file is detected with probability
// 1 - 2^-128 (xxHash's SMHasher results; the collision bound of a 128-bit hash).
#pragma once
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

namespace dosator {

struct Digest {
  std::uint64_t high = 0, low = 0;
  std::string hex() const; // 32 lower-case hex digits, high word first
  // Parses hex(); throws std::invalid_argument on anything else.
  static Digest from_hex(const std::string& text);
  friend bool operator==(const Digest&, const Digest&) = default;
};

Digest digest_bytes(const void* data, std::size_t size);

// Digest of the bytes of `path` from `offset` to the end. std::runtime_error naming the file when it cannot
// be read (or is shorter than `offset`).
Digest file_digest(const std::filesystem::path& path, std::uint64_t offset = 0);

} // namespace dosator
