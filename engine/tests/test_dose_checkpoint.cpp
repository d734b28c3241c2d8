// Dose checkpoints (dose_checkpoint.hpp, issue 14 items 3 and 5) and the output lock (lock_file.hpp, item 4):
// the checkpoint is one file with the state and the partial trace; the bed is identified by the digest of its
// bytes, not its path; a second lock on one output is refused naming the holder, and a lock's file goes with
// it.
#include "dosator/io/digest.hpp"
#include "dosator/io/lock_file.hpp"
#include "dosator/process/dose_checkpoint.hpp"

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <bit>
#include <cstdint>
#include <filesystem>

namespace fs = std::filesystem;
using namespace dosator;

namespace {

class DoseCheckpointTest : public test::ScratchDirTest {
protected:
  // A checkpoint of the small bed at step 7 with a two-column partial trace ending there.
  DoseCheckpoint write_one() {
    test::spit(dir / "bed.h5", "the bed's bytes");
    DoseCheckpoint ck{dir / "run.h5.checkpoint.h5", "dt = 1e-7\n", (dir / "bed.h5").string(),
                      file_digest(dir / "bed.h5")};
    Simulation::State s = test::small_bed().state();
    s.steps = 7;
    partial.add("t", {0.0, 0.1, -0.0}, "s");
    partial.add("mass", {1.0 / 3.0, 5e-324, 2.0});
    partial.number_attributes = {{"steps", 7}, {"partial", 1}, {"wall_seconds", 2.5}};
    partial.text_attributes = {{"bed", ck.bed}};
    write_checkpoint(ck, s, partial);
    return ck;
  }
  Trace partial;
};

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (std::bit_cast<std::uint64_t>(a[k]) != std::bit_cast<std::uint64_t>(b[k])) return false;
  return true;
}

} // namespace

// The partial trace comes back from the checkpoint alone, bitwise (a denormal and -0 included), with its
// units and attributes; the state is the state written (its step count).
TEST_F(DoseCheckpointTest, StateAndPartialTraceAreOneFile) {
  const DoseCheckpoint ck = write_one();
  EXPECT_TRUE(test::no_temp_files(dir));
  const ResumePoint r = read_checkpoint(ck);
  EXPECT_EQ(r.state.steps, 7);
  EXPECT_EQ(r.state.particles.size(), test::small_bed().particles().size());
  ASSERT_EQ(r.partial.names, partial.names);
  for (const std::string& name : partial.names)
    EXPECT_TRUE(same_bits(r.partial.column(name), partial.column(name))) << name;
  EXPECT_EQ(r.partial.units, partial.units);
  EXPECT_EQ(r.partial.number_attributes, partial.number_attributes);
  EXPECT_EQ(r.partial.text_attributes.at("bed"), ck.bed);
}

// The same bytes at another path are the same bed; other bytes at the same path are not (both named).
TEST_F(DoseCheckpointTest, BedIsIdentifiedByContent) {
  DoseCheckpoint ck = write_one();
  fs::create_directories(dir / "elsewhere");
  fs::copy_file(dir / "bed.h5", dir / "elsewhere" / "copy.h5");
  DoseCheckpoint moved = ck;
  moved.bed = (dir / "elsewhere" / "copy.h5").string();
  moved.bed_digest = file_digest(moved.bed);
  EXPECT_EQ(read_checkpoint(moved).state.steps, 7);

  test::spit(dir / "bed.h5", "the bed's bytes, changed");
  ck.bed_digest = file_digest(dir / "bed.h5");
  const std::string message = test::thrown([&] { read_checkpoint(ck); });
  EXPECT_NE(message.find(ck.file.string()), std::string::npos) << message;
  EXPECT_NE(message.find("bed " + ck.bed), std::string::npos) << message;
  EXPECT_NE(message.find("--bed " + ck.bed), std::string::npos) << message;
  EXPECT_NE(message.find("other content"), std::string::npos) << message;
  EXPECT_NE(message.find("same path"), std::string::npos) << message;
}

// Another configuration, a missing checkpoint, or a partial trace of another step: refused, by name.
TEST_F(DoseCheckpointTest, ForeignCheckpointsAreRefused) {
  DoseCheckpoint ck = write_one();
  DoseCheckpoint other = ck;
  other.config_text = "dt = 2e-7\n";
  EXPECT_NE(test::thrown([&] { read_checkpoint(other); }).find("different configuration"), std::string::npos);
  other = ck;
  other.file = dir / "none.h5";
  EXPECT_NE(test::thrown([&] { read_checkpoint(other); }).find("no checkpoint"), std::string::npos);
  partial.number_attributes["steps"] = 6;
  write_checkpoint(
      ck,
      [] {
        Simulation::State s = test::small_bed().state();
        s.steps = 7;
        return s;
      }(),
      partial);
  EXPECT_NE(test::thrown([&] { read_checkpoint(ck); }).find("does not end at the checkpoint's step 7"),
            std::string::npos);
}

class OutputLockTest : public test::ScratchDirTest {};

// flock(2) locks belong to an open file description, so a second lock in this process conflicts like one in
// another process: refused with the holder's pid and the lock file; free again once the first is gone, and
// the lock file with it.
TEST_F(OutputLockTest, SecondWriterIsRefusedNamingTheFirst) {
  const fs::path out = dir / "trace.h5";
  {
    const OutputLock first(out);
    EXPECT_TRUE(fs::exists(dir / "trace.h5.lock"));
    const std::string message = test::thrown([&] { const OutputLock second(out); });
    EXPECT_NE(message.find("pid " + std::to_string(::getpid())), std::string::npos) << message;
    EXPECT_NE(message.find("trace.h5.lock"), std::string::npos) << message;
    EXPECT_NE(message.find(out.string()), std::string::npos) << message;
    // Another name of the same file shares the lock.
    EXPECT_NE(test::thrown([&] { const OutputLock second(dir / "." / "trace.h5"); }), "(no InputError)");
  }
  EXPECT_FALSE(fs::exists(dir / "trace.h5.lock"));
  const OutputLock again(out);
}

// A lock file without a holder (its run was killed) is taken over; a missing folder is an InputError naming
// it.
TEST_F(OutputLockTest, StaleLockIsTakenOverAndMissingFolderIsNamed) {
  test::spit(dir / "trace.h5.lock", "pid 1 on host gone, started long ago\n");
  { const OutputLock lock(dir / "trace.h5"); }
  const std::string message = test::thrown([&] { const OutputLock lock(dir / "missing" / "trace.h5"); });
  EXPECT_NE(message.find((dir / "missing").string()), std::string::npos) << message;
  EXPECT_NE(message.find("No such file or directory"), std::string::npos) << message;
}

// The temporaries of killed writers of a locked file go; other files, and other files' temporaries, stay.
TEST_F(OutputLockTest, StaleTemporariesAreRemoved) {
  for (const char* name : {"trace.h5.tmp.123", "trace.h5.tmp.45x", "other.h5.tmp.9", "trace.h5"})
    test::spit(dir / name, "x");
  const OutputLock lock(dir / "trace.h5");
  lock.remove_stale_temporaries(dir / "trace.h5");
  EXPECT_FALSE(fs::exists(dir / "trace.h5.tmp.123"));
  EXPECT_TRUE(fs::exists(dir / "trace.h5.tmp.45x"));
  EXPECT_TRUE(fs::exists(dir / "other.h5.tmp.9"));
  EXPECT_TRUE(fs::exists(dir / "trace.h5"));
}
