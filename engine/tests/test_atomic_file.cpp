// write_file_atomically / replace_file_atomically (atomic_file.hpp): the target is replaced only by a
// complete file, a failed write leaves the old file and no temporary, and the bytes written are the bytes
// read.
#include "dosator/io/atomic_file.hpp"

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace fs = std::filesystem;
using namespace dosator;

namespace {

class AtomicFile : public test::ScratchDirTest {};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Every byte value, a NUL, CR LF and a long run: binary mode must keep all of them.
std::string awkward_bytes() {
  std::string s;
  for (int b = 0; b < 256; ++b)
    s.push_back(static_cast<char>(b));
  s += "line\r\nnext\n";
  s += std::string(100000, 'x');
  s.push_back('\0');
  return s;
}

} // namespace

TEST_F(AtomicFile, ContentRoundTripsAndReplacesTheOldFile) {
  const fs::path path = dir / "out.txt";
  test::spit(path, "old content that is longer than the new one\n");
  const std::string bytes = awkward_bytes();
  write_file_atomically(path, [&](std::ostream& out) { out << bytes; });
  EXPECT_EQ(slurp(path), bytes);
  write_file_atomically(path, [](std::ostream& out) { out << "short\n"; });
  EXPECT_EQ(slurp(path), "short\n"); // truncated, not overwritten in place
  EXPECT_TRUE(test::no_temp_files(dir));
}

TEST_F(AtomicFile, WriterThatThrowsMidwayLeavesTheOldFileAndNoTemporary) {
  const fs::path path = dir / "out.txt";
  test::spit(path, "complete old file\n");
  bool started = false;
  EXPECT_THROW(write_file_atomically(path,
                                     [&](std::ostream& out) {
                                       out << std::string(1 << 20, 'n'); // larger than any stream buffer
                                       out.flush();
                                       started = true;
                                       throw std::runtime_error("disk full (simulated)");
                                     }),
               std::runtime_error);
  EXPECT_TRUE(started);
  EXPECT_EQ(slurp(path), "complete old file\n");
  EXPECT_TRUE(test::no_temp_files(dir));
  // Without an old file, a failed write leaves nothing at all.
  EXPECT_THROW(write_file_atomically(dir / "new.txt",
                                     [](std::ostream& out) {
                                       out << "half";
                                       throw std::runtime_error("simulated");
                                     }),
               std::runtime_error);
  EXPECT_FALSE(fs::exists(dir / "new.txt"));
  EXPECT_TRUE(test::no_temp_files(dir));
}

TEST_F(AtomicFile, TargetIsUntouchedUntilTheWriterHasFinished) {
  const fs::path path = dir / "out.txt";
  test::spit(path, "old\n");
  write_file_atomically(path, [&](std::ostream& out) {
    out << "new\n";
    out.flush();
    EXPECT_EQ(slurp(path), "old\n"); // readers see the old file while the new one is written
  });
  EXPECT_EQ(slurp(path), "new\n");
}

TEST_F(AtomicFile, FailuresNameTheFileAndLeaveNothingBehind) {
  const fs::path missing = dir / "no_such_dir" / "out.txt";
  try {
    write_file_atomically(missing, [](std::ostream& out) { out << "x"; });
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(missing.string()), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir / "no_such_dir"));
  // A target that cannot be replaced (a non-empty folder): the rename fails, the temporary is removed.
  fs::create_directories(dir / "busy" / "inside");
  EXPECT_THROW(write_file_atomically(dir / "busy", [](std::ostream& out) { out << "x"; }),
               std::runtime_error);
  EXPECT_TRUE(fs::is_directory(dir / "busy" / "inside"));
  EXPECT_TRUE(test::no_temp_files(dir));
}

TEST_F(AtomicFile, ReplaceHandsTheWriterATemporaryPathInTheSameFolder) {
  const fs::path path = dir / "out.bin";
  fs::path seen;
  replace_file_atomically(path, [&](const fs::path& tmp) {
    seen = tmp;
    std::ofstream out(tmp, std::ios::binary);
    out << "written by its own writer";
  });
  EXPECT_EQ(seen.parent_path(), path.parent_path()); // same file system, so the rename is atomic
  EXPECT_NE(seen, path);
  EXPECT_FALSE(fs::exists(seen));
  EXPECT_EQ(slurp(path), "written by its own writer");
  // A writer that never creates the file: an error, the old target kept.
  EXPECT_THROW(replace_file_atomically(path, [](const fs::path&) {}), std::runtime_error);
  EXPECT_EQ(slurp(path), "written by its own writer");
  EXPECT_TRUE(test::no_temp_files(dir));
}
