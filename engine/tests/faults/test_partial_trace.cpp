// Issue 14 item 10: a partial trace (the number attribute `partial` = 1, written by an interrupted dose)
// makes `dosator export` and `dosator plot` warn, naming the file; a finished trace (no attribute, or 0)
// does not. The traces are written here through write_trace; the program runs as a child process.
#include "dosator/io/child_process.hpp"
#include "dosator/io/trace_file.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace fs = std::filesystem;
using namespace dosator;

namespace {

class PartialTrace : public ::testing::Test {
protected:
  void SetUp() override {
    dir = fs::temp_directory_path() / ("dosator_partial_trace_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir / "scripts");
    // A stand-in plot script (the check is the program's warning, not the plot): writes --out.
    std::ofstream(dir / "scripts" / "plot_trace.py")
        << "import sys\nargs = sys.argv[1:]\nopen(args[args.index('--out') + 1], 'wb').write(b'png')\n";
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }

  fs::path trace(const std::string& name, const double* partial) const {
    Trace t;
    t.add("t", {0.0, 1e-3, 2e-3}, "s");
    t.add("z_rel", {1.0, 0.5, 0.2}, "1");
    if (partial != nullptr) t.number_attributes["partial"] = *partial;
    const fs::path p = dir / name;
    write_trace(p, t);
    return p;
  }

  // Exit status and the combined output of the program with `args` ($DOSATOR_TEST_PROGRAM if set: the
  // same test against another build, e.g. to see it fail before the fix).
  std::pair<int, std::string> run(std::vector<std::string> args) const {
    const char* other = std::getenv("DOSATOR_TEST_PROGRAM");
    args.insert(args.begin(), other != nullptr ? other : DOSATOR_PROGRAM);
    const fs::path log = dir / "out.log";
    const int status = run_child(args, {log});
    std::ifstream in(log);
    std::stringstream s;
    s << in.rdbuf();
    return {status, s.str()};
  }

  fs::path dir;
};

} // namespace

TEST_F(PartialTrace, ExportAndPlotWarnForAPartialTraceOnly) {
  ASSERT_EQ(::setenv("DOSATOR_SCRIPT_DIR", (dir / "scripts").c_str(), 1), 0);
  const double one = 1, zero = 0;
  const fs::path partial = trace("partial.h5", &one);
  const auto [export_status, export_log] =
      run({"export", partial.string(), "--out", (dir / "p.csv").string()});
  EXPECT_EQ(export_status, 0) << export_log;
  EXPECT_NE(export_log.find("dosator export: warning: " + partial.string() + " is a partial trace"),
            std::string::npos)
      << export_log;
  const auto [plot_status, plot_log] = run({"plot", partial.string(), "--out", (dir / "p.png").string()});
  EXPECT_EQ(plot_status, 0) << plot_log;
  EXPECT_NE(plot_log.find("dosator plot: warning: " + partial.string() + " is a partial trace"),
            std::string::npos)
      << plot_log;
  for (const fs::path& finished : {trace("finished.h5", nullptr), trace("resumed.h5", &zero)}) {
    const auto [status, log] = run({"export", finished.string(), "--out", (dir / "f.csv").string()});
    EXPECT_EQ(status, 0) << log;
    EXPECT_EQ(log.find("warning"), std::string::npos) << log;
    const auto [pstatus, plog] = run({"plot", finished.string(), "--out", (dir / "f.png").string()});
    EXPECT_EQ(pstatus, 0) << plog;
    EXPECT_EQ(plog.find("warning"), std::string::npos) << plog;
  }
}
