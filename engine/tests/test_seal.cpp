// The integrity seal (io/seal.hpp, docs/file-formats.md "Integrity"): every HDF5 file dosator writes carries
// it, File::open checks it before HDF5 reads a byte, each kind of damage is refused with its reason, a file
// without a seal is refused with the way to add one, and `dosator seal` (seal_hdf5_file) adds one without
// changing the content.
#include "dosator/error.hpp"
#include "dosator/io/digest.hpp"
#include "dosator/io/hdf5.hpp"
#include "dosator/io/seal.hpp"
#include "dosator/io/trace_file.hpp"
#include "dosator/version.hpp"

#include "hdf5_test_support.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace fs = std::filesystem;
using namespace dosator;

namespace {

class Seal : public test::Hdf5ScratchDirTest {};

using test::slurp;

Trace sample_trace() {
  Trace t;
  std::vector<double> time(1000), mass(1000);
  for (std::size_t k = 0; k < time.size(); ++k) {
    time[k] = 1e-6 * static_cast<double>(k);
    mass[k] = 1e-9 * static_cast<double>(k * k % 101);
  }
  t.add("t", time, "s");
  t.add("mass", mass, "kg");
  t.text_attributes["config"] = "dt = 1e-7\n";
  t.number_attributes["dt"] = 1e-7;
  return t;
}

// `read` as read back against `written` as given to write_trace (which adds program_version).
void expect_same_trace(Trace read, const Trace& written) {
  const Trace& a = read;
  const Trace& b = written;
  EXPECT_EQ(read.text_attributes["program_version"], std::string(version));
  read.text_attributes.erase("program_version");
  EXPECT_EQ(a.names, b.names); // creation order kept
  EXPECT_EQ(a.columns, b.columns);
  EXPECT_EQ(a.units, b.units);
  EXPECT_EQ(a.text_attributes, b.text_attributes);
  EXPECT_EQ(a.number_attributes, b.number_attributes);
}

// The reason File::open gives for `p`, or "(opened)".
std::string refusal(const fs::path& p) {
  try {
    (void)h5::File::open(p);
  } catch (const h5::Error& e) {
    return e.what();
  }
  return "(opened)";
}

} // namespace

// The layout of docs/file-formats.md, checked with digests computed here (digest.hpp is tested against
// xxhsum): four lines, then zeros up to byte 512, where the HDF5 superblock starts.
TEST_F(Seal, EveryWrittenFileCarriesTheDocumentedSeal) {
  write_trace(dir / "t.h5", sample_trace());
  const std::string bytes = slurp(dir / "t.h5");
  ASSERT_GT(bytes.size(), seal::block_size);
  const std::string content = bytes.substr(seal::block_size);
  const std::string body = "dosator-hdf5-seal 1\ncontent-bytes " + std::to_string(content.size()) +
                           "\ncontent-xxh3-128 " + digest_bytes(content.data(), content.size()).hex() + "\n";
  const std::string text = body + "seal-xxh3-128 " + digest_bytes(body.data(), body.size()).hex() + "\n";
  EXPECT_EQ(bytes.substr(0, text.size()), text);
  EXPECT_EQ(bytes.substr(text.size(), seal::block_size - text.size()),
            std::string(seal::block_size - text.size(), '\0'));
  EXPECT_EQ(content.substr(0, 8), std::string("\x89HDF\r\n\x1a\n", 8)); // the superblock
  EXPECT_EQ(seal::check(dir / "t.h5").state, seal::State::sealed);
  expect_same_trace(read_trace(dir / "t.h5"), sample_trace());
  EXPECT_TRUE(test::no_temp_files(dir));
}

TEST_F(Seal, EachDamageIsRefusedWithItsReason) {
  write_trace(dir / "t.h5", sample_trace());
  const std::string bytes = slurp(dir / "t.h5");
  const fs::path p = dir / "bad.h5";
  auto reason_for = [&](const std::string& damaged) {
    test::spit(p, damaged);
    return refusal(p);
  };
  auto flipped = [&](std::size_t at, int mask = 0x10) {
    std::string d = bytes;
    d[at] = static_cast<char>(d[at] ^ mask);
    return d;
  };
  EXPECT_EQ(reason_for(bytes), "(opened)");
  EXPECT_EQ(reason_for(flipped(bytes.size() / 2)), p.string() + ": damaged: content digest mismatch");
  EXPECT_EQ(reason_for(flipped(seal::block_size)), p.string() + ": damaged: content digest mismatch");
  EXPECT_EQ(reason_for(bytes.substr(0, bytes.size() - 1)),
            p.string() + ": truncated: " + std::to_string(bytes.size() - 1) + " bytes, the seal says " +
                std::to_string(bytes.size()));
  EXPECT_EQ(reason_for(bytes.substr(0, 300)), p.string() + ": truncated: 300 bytes, shorter than its seal");
  EXPECT_NE(reason_for(bytes + "x").find("1 bytes after the sealed content"), std::string::npos);
  // The seal's own text: a digit of the length (still a number: the seal's digest), the magic line, the
  // padding.
  EXPECT_EQ(reason_for(flipped(34, 0x01)), p.string() + ": damaged: integrity seal digest mismatch");
  EXPECT_EQ(reason_for(flipped(2)), p.string() + ": damaged: integrity seal unreadable (magic line)");
  EXPECT_NE(reason_for(flipped(400)).find("damaged: bytes after the integrity seal"), std::string::npos);
  EXPECT_EQ(reason_for("not HDF5 at all\n"), p.string() + ": not an HDF5 file");
  EXPECT_EQ(reason_for(""), p.string() + ": not an HDF5 file");
  // Through a reader of the engine: InputError (exit 2) naming the file and the reason.
  test::spit(p, flipped(bytes.size() / 2));
  EXPECT_NE(
      test::thrown([&] { (void)read_trace(p); }).find(p.string() + ": damaged: content digest mismatch"),
      std::string::npos);
}

// An HDF5 file without a user block (as dosator wrote them before seals, or h5py does): the sealed file's
// HDF5 part alone (HDF5 finds a superblock that moved and adjusts its base address). It is refused by
// every reader with the way out, and `dosator seal` gives it a seal without changing the content.
TEST_F(Seal, UnsealedFilesAreRefusedUntilSealedWithTheSameContent) {
  write_trace(dir / "t.h5", sample_trace());
  const fs::path plain = dir / "plain.h5";
  test::spit(plain, slurp(dir / "t.h5").substr(seal::block_size));
  EXPECT_EQ(seal::check(plain).state, seal::State::unsealed);
  const std::string msg = test::thrown([&] { (void)read_trace(plain); });
  EXPECT_NE(msg.find(plain.string() + ": an HDF5 file without an integrity seal"), std::string::npos) << msg;
  EXPECT_NE(msg.find("dosator seal FILE"), std::string::npos) << msg;

  EXPECT_TRUE(seal_hdf5_file(plain));
  EXPECT_EQ(seal::check(plain).state, seal::State::sealed);
  expect_same_trace(read_trace(plain), sample_trace());
  EXPECT_TRUE(test::no_temp_files(dir));
  // Sealed already: verified, left byte for byte as it was.
  const std::string sealed = slurp(plain);
  EXPECT_FALSE(seal_hdf5_file(plain));
  EXPECT_EQ(slurp(plain), sealed);

  // Damaged or foreign files are not sealed (that would bless the damage): InputError, file untouched.
  std::string damaged = sealed;
  damaged[damaged.size() / 2] ^= 1;
  test::spit(plain, damaged);
  EXPECT_NE(test::thrown([&] { (void)seal_hdf5_file(plain); }).find("content digest mismatch"),
            std::string::npos);
  EXPECT_EQ(slurp(plain), damaged);
  test::spit(dir / "text.h5", "hello\n");
  EXPECT_NE(test::thrown([&] { (void)seal_hdf5_file(dir / "text.h5"); }).find("not an HDF5 file"),
            std::string::npos);
}

// A write that fails leaves nothing: the target is not created, the temporary is removed (the full-disk
// case itself is engine/tests/faults/full_disk.sh).
TEST_F(Seal, WriteFailuresNameTheFileAndTheReason) {
  const fs::path missing = dir / "no_such_dir" / "t.h5";
  try {
    write_trace(missing, sample_trace());
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(missing.string() + ": cannot write"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("No such file or directory"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(test::no_temp_files(dir));
}

namespace {

// A plain HDF5 file at `p` (File::create: a zero user block) with `n` pseudo-random doubles (a 64-bit LCG,
// Knuth's MMIX constants): deflate leaves them about 8 n bytes, several pieces of the 1 MiB digest buffer.
void write_unsealed(const fs::path& p, std::size_t n) {
  h5::File f = h5::File::create(p, p.string());
  std::vector<double> v(n);
  std::uint64_t x = 1;
  for (double& e : v) {
    x = x * 6364136223846793005ULL + 1442695040888963407ULL;
    e = static_cast<double>(x >> 11) * 0x1p-53;
  }
  f.write("v", v);
  f.close();
}

} // namespace

// seal::seal_file seals a file on disk, streaming its content (here several pieces of the 1 MiB buffer):
// exactly the seal of the documented layout (the digest of the bytes after the block, computed here from the
// whole file), and each damage after it is detected.
TEST_F(Seal, AFileSealedOnDiskVerifiesAndDamageIsDetected) {
  const fs::path p = dir / "big.h5";
  write_unsealed(p, std::size_t{1} << 19);
  const std::string plain = slurp(p);
  ASSERT_GT(plain.size(), seal::block_size + (std::size_t{3} << 20));
  EXPECT_EQ(plain.substr(0, seal::block_size), std::string(seal::block_size, '\0')); // HDF5 leaves it zero
  seal::seal_file(p, "big");
  const std::string bytes = slurp(p);
  ASSERT_EQ(bytes.size(), plain.size());
  EXPECT_EQ(bytes.substr(seal::block_size), plain.substr(seal::block_size)); // only the block changed
  const std::string content = bytes.substr(seal::block_size);
  const std::string body = "dosator-hdf5-seal 1\ncontent-bytes " + std::to_string(content.size()) +
                           "\ncontent-xxh3-128 " + digest_bytes(content.data(), content.size()).hex() + "\n";
  EXPECT_EQ(bytes.substr(0, body.size()), body);
  EXPECT_EQ(seal::check(p).state, seal::State::sealed);
  EXPECT_EQ(refusal(p), "(opened)");
  // A flipped byte in the last of the digest's pieces, and one in the first.
  for (const std::size_t at : {bytes.size() - 100, seal::block_size + 10}) {
    std::string damaged = bytes;
    damaged[at] = static_cast<char>(damaged[at] ^ 0x04);
    test::spit(dir / "bad.h5", damaged);
    EXPECT_EQ(refusal(dir / "bad.h5"), (dir / "bad.h5").string() + ": damaged: content digest mismatch")
        << at;
  }
  // Sealed twice: refused (the block is no longer zero), the file left as it was.
  EXPECT_THROW(seal::seal_file(p, "big"), std::invalid_argument);
  EXPECT_EQ(slurp(p), bytes);
  try {
    seal::seal_file(dir / "missing.h5", "shown");
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()),
              "shown: cannot seal " + (dir / "missing.h5").string() + ": No such file or directory");
  }
}

// A writer killed while its file is being written (here by SIGKILL in a child process, half-way through the
// datasets: the HDF5 file exists on disk, unsealed, under its temporary name) leaves the old file intact and
// readable; its temporary, which carries no seal, is refused if opened (the next run removes it as stale:
// test_atomic_file.cpp).
TEST_F(Seal, AnInterruptedWriteLeavesTheOldFileAndNoSealedOutput) {
  const fs::path p = dir / "t.h5";
  write_trace(p, sample_trace());
  const std::string before = slurp(p);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    write_hdf5_atomically(p, [](h5::File& f) {
      f.write("a", std::vector<double>(std::size_t{1} << 18, 1.0));
      std::raise(SIGKILL);
    });
    std::_Exit(3); // not reached
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << status;
  EXPECT_EQ(slurp(p), before);
  expect_same_trace(read_trace(p), sample_trace());
  const fs::path tmp = p.string() + ".tmp." + std::to_string(child);
  ASSERT_TRUE(fs::exists(tmp));
  EXPECT_NE(seal::check(tmp).state, seal::State::sealed);
  EXPECT_NE(refusal(tmp), "(opened)");
  fs::remove(tmp);
}
