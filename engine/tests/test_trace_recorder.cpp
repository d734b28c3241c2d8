// The trace recorder (process/trace_recorder.hpp): rows sampled together in registration order, a Trace with
// the names and units in that order, a partial trace restored for a resumed run.
#include "dosator/error.hpp"
#include "dosator/io/trace_file.hpp"
#include "dosator/process/trace_recorder.hpp"

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

using namespace dosator;

namespace {

class TraceRecorderTest : public test::ScratchDirTest {};

using test::thrown;

// Rows over a counter: t = n dt, x = n^2 (exact in doubles), in that order, plus a third that counts calls.
struct Counter {
  double n = 0;
  int calls = 0;
  void rows(TraceRecorder& r) {
    r.add("t", "s", [this] { return n * 0.25; });
    r.add("x", "m", [this] { return n * n; });
    r.add("calls", "1", [this] { return static_cast<double>(++calls); });
  }
};

} // namespace

TEST_F(TraceRecorderTest, RecordSamplesEveryRowOnceInOrder) {
  TraceRecorder r;
  Counter c;
  c.rows(r);
  for (int k = 0; k < 4; ++k) {
    c.n = k;
    r.record();
  }
  EXPECT_EQ(r.samples(), 4U);
  EXPECT_EQ(c.calls, 4);
  EXPECT_EQ(r.column("t"), (std::vector<double>{0, 0.25, 0.5, 0.75}));
  EXPECT_EQ(r.column("x"), (std::vector<double>{0, 1, 4, 9}));
  EXPECT_THROW((void)r.column("y"), std::out_of_range);
  const Trace t = r.trace();
  EXPECT_EQ(t.names, (std::vector<std::string>{"t", "x", "calls"}));
  EXPECT_EQ(t.units.at("t"), "s");
  EXPECT_EQ(t.units.at("x"), "m");
  EXPECT_EQ(t.units.at("calls"), "1");
  EXPECT_EQ(t.column("calls"), (std::vector<double>{1, 2, 3, 4}));
  EXPECT_TRUE(t.text_attributes.empty());
}

TEST_F(TraceRecorderTest, RowsAreRegisteredOnceBeforeRecording) {
  TraceRecorder r;
  r.add("t", "s", [] { return 0.0; });
  EXPECT_THROW(r.add("t", "m", [] { return 1.0; }), std::invalid_argument);
  r.record();
  EXPECT_THROW(r.add("late", "1", [] { return 1.0; }), std::logic_error);
}

// A resumed run: the columns of the written partial trace come back, and new samples append to them.
TEST_F(TraceRecorderTest, RestoreAppendsToAPartialTrace) {
  TraceRecorder first;
  Counter c;
  c.rows(first);
  for (int k = 0; k < 3; ++k) {
    c.n = k;
    first.record();
  }
  write_trace(dir / "part.h5", first.trace());
  TraceRecorder second;
  Counter d;
  d.rows(second);
  second.restore(read_trace(dir / "part.h5"), dir / "part.h5");
  EXPECT_EQ(second.samples(), 3U);
  d.n = 3;
  second.record();
  EXPECT_EQ(second.column("t"), (std::vector<double>{0, 0.25, 0.5, 0.75}));
  EXPECT_EQ(second.column("x"), (std::vector<double>{0, 1, 4, 9}));

  Trace missing = first.trace();
  missing.names.pop_back();
  missing.columns.pop_back();
  TraceRecorder third;
  Counter e;
  e.rows(third);
  EXPECT_EQ(thrown([&] { third.restore(missing, dir / "m.h5"); }),
            (dir / "m.h5").string() + ": the partial trace has no dataset 'calls'");
}
