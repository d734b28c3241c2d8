// The integrity seal of dosator's HDF5 files (docs/file-formats.md, "Integrity"). Every HDF5 file dosator
// writes starts with a 512-byte HDF5 user block (the library places the superblock after it and never
// reads it) that holds the seal, a short ASCII text padded with NUL bytes:
//
//   dosator-hdf5-seal 1\n                      magic and seal format version
//   content-bytes <N>\n                        the file is exactly 512 + N bytes
//   content-xxh3-128 <32 hex digits>\n         XXH3-128 of the N bytes from offset 512 to the end
//   seal-xxh3-128 <32 hex digits>\n            XXH3-128 of the three lines above (the seal's own text)
//
// A reader checks the seal with plain file I/O before the HDF5 library parses a byte of the file, so that a
// damaged or truncated file is refused instead of being misread, crashing or hanging the library (issue 14).
// No HDF5 here: the seal is bytes and digests only.
#pragma once
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

namespace dosator::seal {

inline constexpr std::size_t block_size = 512; // the HDF5 user block (a power of two >= 512)

enum class State {
  sealed,   // the seal is intact and the content matches it
  unsealed, // an HDF5 file without a user block (HDF5 signature at offset 0): no seal to check
  damaged,  // a seal that is unreadable, or content that does not match it (truncated, changed, extended)
  foreign,  // neither a sealed nor a plain HDF5 file
};

struct Verdict {
  State state = State::foreign;
  std::string reason; // why it is not sealed, e.g. "damaged: content digest mismatch"; empty when sealed
};

// Reads the seal and the content of `path` and compares them. std::runtime_error naming the file when it
// cannot be read.
Verdict check(const std::filesystem::path& path);

// Seals the file at `path` in place: an HDF5 file written with a block_size user block, which HDF5 leaves
// zero. Its content (the bytes after the block) is digested by reading the file back in fixed 1 MiB pieces,
// then the seal is written into the block with pwrite(2); nothing is flushed (the caller's fsync does).
// `display` names the file in messages: std::runtime_error "<display>: cannot seal <path>: <strerror>" when
// it cannot be read or written, std::invalid_argument if the block is not zero.
void seal_file(const std::filesystem::path& path, const std::string& display);

} // namespace dosator::seal
