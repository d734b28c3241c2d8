// The process-study file: sweep expansion (sorted by x, coupled keys, bed keys to the bed), the errors that
// name the file, and the summary of a trace.
#include "dosator/validation/study.hpp"

#include "dosator/error.hpp"
#include "dosator/io/trace_file.hpp"
#include "study_file_test.hpp"

#include <gtest/gtest.h>

namespace dosator::validation {
namespace {

namespace fs = std::filesystem;

class SweepFile : public test::StudyFileTest {
protected:
  // A sweep study of the ci Luding bed and run 1 with `sweep` in its [sweep] table.
  fs::path write(const std::string& sweep) const {
    return write_study("run = \"" DOSATOR_VALIDATION_DIR "/runs/ci/run01_luding.toml\"\n[sweep]\n" + sweep);
  }
  std::string error_of(const std::string& sweep) const {
    return error_message([&] { (void)load_sweep_study(write(sweep)); });
  }
};

TEST_F(SweepFile, OneKeyIsSortedByValue) {
  const SweepStudy s = load_sweep_study(write("keys = [\"process.gap\"]\nvalues = [1e-3, 0.2e-3, 0.6e-3]\n"));
  ASSERT_EQ(s.points.size(), 3u);
  EXPECT_EQ(s.points[0].x, 0.2e-3);
  EXPECT_EQ(s.points[2].x, 1e-3);
  // The shortest text that reads back exactly (std::to_chars): 2e-04 (5 characters) rather than 0.0002.
  EXPECT_EQ(s.points[0].run_sets, (std::vector<std::string>{"process.gap=2e-04"}));
  EXPECT_TRUE(s.points[0].bed_sets.empty()); // a run key: every point shares the base bed
}

TEST_F(SweepFile, CoupledKeysMoveTogetherAndBedKeysGoToTheBed) {
  // Constant precompression ratio h / cl = 2 (thesis 4.4): h is a bed key, cl a run key; x = h.
  const SweepStudy s =
      load_sweep_study(write("keys = [\"tube.chamber_length\", \"bed.height\"]\nx = \"bed.height\"\n"
                             "values = [[1.5e-3, 3e-3], [1e-3, 2e-3]]\n"));
  ASSERT_EQ(s.points.size(), 2u);
  EXPECT_EQ(s.x_key, 1u);
  EXPECT_EQ(s.points[0].x, 2e-3);
  EXPECT_EQ(s.points[0].run_sets, (std::vector<std::string>{"tube.chamber_length=0.001"}));
  EXPECT_EQ(s.points[0].bed_sets, (std::vector<std::string>{"bed.height=0.002"}));
}

TEST_F(SweepFile, ErrorsNameTheFileAndTheProblem) {
  EXPECT_NE(error_of("keys = [\"process.gap\"]\nvalues = [[1e-3, 2e-3]]\n")
                .find("has 2 number(s), the sweep has 1"),
            std::string::npos);
  EXPECT_NE(error_of("keys = [\"process.gap\"]\nvalues = [1e-3, 1e-3]\n").find("two points have x"),
            std::string::npos);
  EXPECT_NE(error_of("keys = [\"process.gap\"]\nx = \"tube.chamber_length\"\nvalues = [1e-3]\n")
                .find("not one of the keys"),
            std::string::npos);
  const std::string e = error_of("keys = [\"process.gap_width\"]\nvalues = [1e-3]\n");
  EXPECT_NE(e.find("study.toml"), std::string::npos) << e;
  EXPECT_NE(e.find("process.gap_width"), std::string::npos) << e;
  EXPECT_NE(
      error_of("keys = [\"process.gap\"]\nto = [\"both\", \"run\"]\nvalues = [1e-3]\n").find("one entry"),
      std::string::npos);
}

TEST_F(SweepFile, StoreIsRelativeToTheStudyFile) {
  const std::string sweep = "[sweep]\nkeys = [\"process.gap\"]\nvalues = [0.6e-3]\n";
  const std::string run = "run = \"" DOSATOR_VALIDATION_DIR "/runs/ci/run01_luding.toml\"\n";
  EXPECT_TRUE(load_sweep_study(write_study(run + sweep)).store_dir.empty()); // no key: no store
  const SweepStudy s = load_sweep_study(write_study(run + "store = \"sub/../traces\"\n" + sweep));
  EXPECT_EQ(s.store_dir, fs::absolute(dir / "traces"));
  EXPECT_EQ(point_name(s.points[0]), "x_6e-04"); // <store>/x_6e-04.h5
}

TEST_F(SweepFile, SummaryOfATrace) {
  Trace t;
  t.add("t", {0, 1, 2}, "s");
  t.add("mass", {0, 3e-6, 2.5e-6}, "kg");
  t.add("pressure", {0, 4200, 100}, "Pa");
  t.add("rho_rel", {0, 0.5, 0.45}, "-");
  write_trace(dir / "t.h5", t);
  const PointSummary p = summarise_trace(dir / "t.h5", 0.6e-3);
  EXPECT_DOUBLE_EQ(p.final_mass_mg, 2.5);
  EXPECT_DOUBLE_EQ(p.peak_pressure_kPa, 4.2);
  EXPECT_DOUBLE_EQ(p.rho_rel_end, 0.45);
}

} // namespace
} // namespace dosator::validation
