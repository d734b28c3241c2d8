// Bit-flip sweep (issue 14, item 1): a small bed, a checkpoint-like state file and a trace, written by the
// engine's writers, each get one bit flipped at a few hundred offsets spread over the whole file -- the
// user block, the superblock, object headers, B-trees, heaps and chunk data alike -- and are read back by
// the engine's readers. Each read must either be refused with InputError or give exactly the clean result.
// Each read runs in a forked child with an alarm, so that a crash (segfault inside HDF5) or a hang (a
// corrupt heap that loops) fails the test instead of the test program.
#include "dosator/core/walls.hpp"
#include "dosator/error.hpp"
#include "dosator/io/state_file.hpp"
#include "dosator/io/trace_file.hpp"
#include "dosator/process/bed_file.hpp"

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <cstring>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

namespace fs = std::filesystem;
using namespace dosator;

namespace {

class BitFlip : public test::ScratchDirTest {};

constexpr int offsets_per_file = 160;   // x 3 files; about 10 ms per read on 2 cores
constexpr unsigned read_timeout_s = 20; // a clean read takes milliseconds: more is a hang

// Everything a reader returns, as bytes, so that "exactly the clean result" is one string comparison.
class Fingerprint {
public:
  template <class T>
  void add(const std::vector<T>& v) {
    add_bytes(v.size());
    out_.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(T)));
  }
  template <class T>
  void add_bytes(const T& v) {
    out_.write(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void add(const std::string& s) {
    add_bytes(s.size());
    out_ << s;
  }
  template <class V>
  void add(const std::map<std::string, V>& m) {
    for (const auto& [k, v] : m) {
      add(k);
      if constexpr (std::is_same_v<V, std::string>)
        add(v);
      else
        add_bytes(v);
    }
  }
  void add(const std::vector<ContactHistory>& h) {
    for (const ContactHistory& c : h) {
      add_bytes(c.spring);
      add_bytes(c.delta_max);
      add_bytes(c.sliding);
    }
  }
  void add(const Simulation::State& s) {
    s.particles.for_each_field([&](const char*, const char*, const auto& values) { add(values); });
    add_bytes(s.particles.next_id);
    add(s.list.row_start);
    add(s.list.partner);
    add(s.list.slab_start);
    add(s.list.position_at_build);
    add(s.list.history);
    add_bytes(s.list.skin);
    add_bytes(s.list.builds);
    for (const auto& w : s.wall_history)
      add(w.dense());
    add_bytes(s.time);
    add_bytes(s.steps);
  }
  std::string str() const { return out_.str(); }

private:
  std::ostringstream out_;
};

std::string bed_fingerprint(const fs::path& p) {
  const BedFile b = read_bed_file(p);
  Fingerprint f;
  f.add(b.state);
  for (double v : {b.box_x, b.box_y, b.bed_height, b.density})
    f.add_bytes(v);
  f.add(b.model.value_or("-") + b.kind.value_or("-") + b.config.value_or("-") + b.program_version);
  f.add(b.other_text);
  f.add(b.other_numbers);
  return f.str();
}

std::string state_fingerprint(const fs::path& p) {
  std::map<std::string, std::string> text;
  std::map<std::string, double> numbers;
  Fingerprint f;
  f.add(read_state(p, &text, &numbers));
  f.add(text);
  f.add(numbers);
  return f.str();
}

std::string trace_fingerprint(const fs::path& p) {
  const Trace t = read_trace(p);
  Fingerprint f;
  for (std::size_t k = 0; k < t.names.size(); ++k) {
    f.add(t.names[k]);
    f.add(t.columns[k]);
  }
  f.add(t.units);
  f.add(t.text_attributes);
  f.add(t.number_attributes);
  return f.str();
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

enum Outcome : int { same = 0, refused = 1, different = 2, other_exception = 3 };

// Reads `p` in a child process: its exit code is the Outcome; a signal (crash, alarm) is reported as -signal.
int read_in_child(const std::function<std::string(const fs::path&)>& read, const fs::path& p,
                  const std::string& clean) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::alarm(read_timeout_s); // SIGALRM's default action ends a hung child
    int code = other_exception;
    try {
      code = read(p) == clean ? same : different;
    } catch (const InputError&) {
      code = refused;
    } catch (...) {
    }
    ::_exit(code);
  }
  int status = 0;
  if (pid < 0 || ::waitpid(pid, &status, 0) != pid) return -1000;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

// Offsets spread evenly over the whole file, plus the first bytes of the user block and of the superblock.
std::vector<std::size_t> offsets(std::size_t size) {
  std::vector<std::size_t> at = {0, 1, 7, 19, 100, 511, 512, 513, 520, 530, 560, size - 1};
  for (int k = 0; k < offsets_per_file; ++k)
    at.push_back(static_cast<std::size_t>(k) * (size - 1) / offsets_per_file +
                 97 * static_cast<std::size_t>(k) % 13);
  return at;
}

void sweep(const fs::path& clean_file, const std::function<std::string(const fs::path&)>& read,
           const fs::path& dir) {
  const std::string bytes = slurp(clean_file);
  const std::string clean = read(clean_file);
  ASSERT_GT(bytes.size(), 1024u);
  int refusals = 0;
  for (const std::size_t at : offsets(bytes.size())) {
    std::string damaged = bytes;
    damaged[at] = static_cast<char>(damaged[at] ^ (1 << (at % 8)));
    const fs::path p = dir / ("flipped" + clean_file.extension().string());
    test::spit(p, damaged);
    const int outcome = read_in_child(read, p, clean);
    EXPECT_TRUE(outcome == same || outcome == refused)
        << clean_file.filename() << ": bit " << at % 8 << " of byte " << at << " of " << bytes.size() << ": "
        << (outcome == different         ? "read as a different result"
            : outcome == other_exception ? "an exception other than InputError"
            : outcome == -SIGALRM        ? "hang (no answer within the timeout)"
                                         : "crash, signal " + std::to_string(-outcome));
    refusals += outcome == refused;
  }
  // The seal covers every byte: nothing flipped may go unnoticed, not even in unused space.
  EXPECT_EQ(refusals, static_cast<int>(offsets(bytes.size()).size())) << clean_file.filename();
}

Simulation::State checkpoint_like_state() {
  Simulation sim = test::small_bed();
  sim.run(300); // rebuilds, pair and wall contacts with history
  return sim.state();
}

} // namespace

TEST_F(BitFlip, BedIsRefusedOrReadExactly) {
  BedFile b;
  b.state = test::small_bed().state();
  b.box_x = b.box_y = 1.5e-3;
  b.bed_height = 1e-3;
  b.density = Material{}.density; // small_bed's particles
  b.model = "luding";
  b.kind = "bed";
  b.config = "seed = 1\n";
  write_bed_file(dir / "bed.h5", b);
  sweep(dir / "bed.h5", bed_fingerprint, dir);
}

TEST_F(BitFlip, CheckpointStateIsRefusedOrReadExactly) {
  write_state(dir / "state.h5", checkpoint_like_state(),
              {{"config", "[output]\nevery = 64\n"}, {"bed", "b"}});
  sweep(dir / "state.h5", state_fingerprint, dir);
}

TEST_F(BitFlip, TraceIsRefusedOrReadExactly) {
  Trace t;
  std::vector<double> time(2000), mass(2000), force(2000);
  for (std::size_t k = 0; k < time.size(); ++k) {
    time[k] = 1e-6 * static_cast<double>(k);
    mass[k] = 1e-6 * std::sin(1e3 * time[k]);
    force[k] = static_cast<double>(k % 17) / 3.0;
  }
  t.add("t", time, "s");
  t.add("chamber_mass", mass, "kg"); // 2000 elements: shuffled and deflated chunks
  t.add("piston_force", force, "N");
  t.text_attributes["config"] = "[process]\nmachine_speed = 5000\n";
  t.number_attributes["dt"] = 2.5e-7;
  write_trace(dir / "trace.h5", t);
  sweep(dir / "trace.h5", trace_fingerprint, dir);
}
