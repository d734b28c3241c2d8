// XXH3-128 digests against the reference tool's values (`xxhsum -H2`, Debian package xxhash 0.8.1), for
// one call and for a file read in several buffers from an offset.
#include "dosator/io/digest.hpp"
#include "test_support.hpp"

#include <fstream>
#include <stdexcept>
#include <string>

namespace dosator {
namespace {

using test::ScratchDirTest;

TEST(Digest, MatchesTheReferenceToolOnShortInputs) {
  EXPECT_EQ(digest_bytes("", 0).hex(), "99aa06d3014798d86001c324468d497f"); // printf '' | xxhsum -H2
  EXPECT_EQ(digest_bytes("dosator", 7).hex(), "8d32d81f9eab09d0c4a48a9237fb8bad");
}

TEST(Digest, HexRoundTripsAndRejectsOtherText) {
  const Digest d = digest_bytes("dosator", 7);
  EXPECT_EQ(Digest::from_hex(d.hex()), d);
  EXPECT_THROW(Digest::from_hex("8d32d81f9eab09d0c4a48a9237fb8ba"), std::invalid_argument);  // 31 digits
  EXPECT_THROW(Digest::from_hex("8D32D81F9EAB09D0C4A48A9237FB8BAD"), std::invalid_argument); // upper case
}

using FileDigest = ScratchDirTest;

TEST_F(FileDigest, ReadsLargeFilesInPiecesFromAnOffset) {
  // 3 MiB + 17 bytes of 'a': more than the 1 MiB read buffer, with a short last piece.
  const auto path = dir / "a.bin";
  {
    std::ofstream out(path, std::ios::binary);
    out << std::string(3145745, 'a');
  }
  EXPECT_EQ(file_digest(path).hex(), "31a2dfc9f24b14c922ef02627b5ca83c");
  EXPECT_EQ(file_digest(path, 1000).hex(), "f41a83ae9183848645ef4fba9c63b9ad"); // tail -c +1001 | xxhsum
  EXPECT_THROW(file_digest(path, 3145746), std::runtime_error);                 // offset past the end
  EXPECT_THROW(file_digest(dir / "missing.bin"), std::runtime_error);
}

} // namespace
} // namespace dosator
