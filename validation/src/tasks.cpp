// Child processes and the job scheduler of `dosator validate`.
#include "tasks.hpp"

#include "dosator/error.hpp"
#include "dosator/io/config.hpp"
#include "dosator/io/hdf5.hpp"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <fstream>
#include <spawn.h>
#include <stdexcept>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

extern char** environ; // NOLINT: POSIX

namespace fs = std::filesystem;

namespace dosator::validation {

namespace {

std::atomic<bool> validate_stop{false};
extern "C" void validate_on_signal(int /*sig*/) {
  validate_stop.store(true);
}

} // namespace

std::string quote_command(const std::vector<std::string>& argv) {
  std::string s;
  for (const std::string& a : argv) {
    if (!s.empty()) s += ' ';
    if (a.find_first_of(" '\"\\$") == std::string::npos)
      s += a;
    else
      s += "'" + a + "'";
  }
  return s;
}

pid_t spawn(const std::vector<std::string>& argv, const fs::path& log) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  posix_spawn_file_actions_addclose(&actions, STDIN_FILENO);
  std::vector<char*> args;
  args.reserve(argv.size() + 1);
  for (const std::string& a : argv)
    args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0].c_str(), &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw std::runtime_error("cannot start " + argv[0] + ": " + std::strerror(rc));
  return pid;
}

bool wait_succeeded(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

std::string log_tail(const fs::path& log, std::size_t lines) {
  std::ifstream in(log);
  std::vector<std::string> all;
  std::string line;
  while (std::getline(in, line))
    all.push_back(line);
  std::string out;
  for (std::size_t k = all.size() > lines ? all.size() - lines : 0; k < all.size(); ++k)
    out += "    | " + all[k] + "\n";
  return out;
}

bool written_from(const fs::path& output, const std::string& config, const char* attribute) {
  if (!fs::exists(output)) return false;
  try {
    const h5::File f = h5::File::open(output);
    return f.has_attribute(attribute) && same_configuration(f.string_attribute(attribute), config);
  } catch (const std::exception&) {
    return false;
  }
}

bool complete_trace(const fs::path& trace) {
  if (!fs::exists(trace) || fs::exists(fs::path(trace.string() + ".checkpoint.h5"))) return false;
  try {
    return !h5::File::open(trace).has_attribute("partial"); // the copy of a checkpoint's partial trace
  } catch (const std::exception&) {
    return false;
  }
}

JobSettings settle_jobs(const fs::path& work, const fs::path& default_work, const fs::path& report,
                        const fs::path& program, int jobs, int threads, bool fresh) {
  if (jobs < 1) throw InputError("--jobs " + std::to_string(jobs) + ": must be >= 1");
  if (threads < 0) throw InputError("--threads " + std::to_string(threads) + ": must be >= 0");
  JobSettings x;
  x.work = fs::absolute(work.empty() ? default_work : work);
  x.report = fs::absolute(report.empty() ? x.work / "report" : report);
  x.program = program.empty() ? fs::read_symlink("/proc/self/exe") : program;
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  x.threads = threads > 0 ? threads : std::max(1, static_cast<int>(cores) / jobs);
  x.jobs = jobs;
  x.reuse = !fresh;
  return x;
}

void reuse_or_resume(Task& dose, const std::string& config, bool allowed) {
  if (!allowed) return;
  if (written_from(dose.output, config) && complete_trace(dose.output))
    dose.state = TaskState::reused;
  else if (written_from(dose.output.string() + ".checkpoint.h5", config)) { // it holds the config, state, trace
    dose.argv.emplace_back("--resume");
    dose.resumed_at_step = checkpoint_step(dose.output.string() + ".checkpoint.h5");
  }
}

void reuse_or_resume_bed(Task& bed, const std::string& config, bool allowed) {
  if (!allowed) return;
  // The checkpoint's root attribute "config" is the bed's configuration text (process/bed.cpp).
  const std::string checkpoint = bed.output.string() + ".checkpoint.h5";
  if (written_from(bed.output, config))
    bed.state = TaskState::reused;
  else if (written_from(checkpoint, config))
    bed.argv.emplace_back("--resume");
}

long checkpoint_step(const fs::path& checkpoint) {
  try {
    const h5::Group partial = h5::File::open(checkpoint).open_group("partial_trace"); // dose_checkpoint.cpp
    return static_cast<long>(partial.double_attribute("steps"));
  } catch (const std::exception&) {
    return 0;
  }
}

namespace {

// The scheduler's state: the tasks and how many are running or finished.
class Scheduler {
public:
  Scheduler(std::vector<Task>& tasks, int jobs) : tasks_(tasks), jobs_(jobs) {
    for (const Task& t : tasks_)
      if (t.state == TaskState::reused) ++finished_;
  }

  // Returns false if interrupted.
  bool run() {
    while (true) {
      if (validate_stop.load() && !signalled_) stop_children();
      fail_dependents();
      while (!signalled_ && running_ < jobs_ && start_next()) {
      }
      if (running_ == 0) break;
      int status = 0;
      const pid_t pid = ::waitpid(-1, &status, WNOHANG);
      if (pid == 0 || (pid < 0 && errno == EINTR)) {
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
        continue;
      }
      if (pid < 0) throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
      finish(pid, status);
    }
    return !signalled_;
  }

private:
  void stop_children() {
    signalled_ = true;
    std::fprintf(stderr,
                 "dosator validate: interrupted; stopping the running jobs (they write checkpoints)\n");
    for (Task& t : tasks_)
      if (t.state == TaskState::running) ::kill(t.pid, SIGTERM);
  }

  // Dependencies that failed fail their runs.
  void fail_dependents() {
    for (Task& t : tasks_)
      if (t.state == TaskState::pending && t.dependency >= 0 &&
          tasks_[t.dependency].state == TaskState::failed) {
        t.state = TaskState::failed;
        t.exit_code = -1;
        ++finished_;
      }
  }

  bool ready(const Task& t) const {
    if (t.state != TaskState::pending) return false;
    return t.dependency < 0 || tasks_[t.dependency].state == TaskState::done ||
           tasks_[t.dependency].state == TaskState::reused;
  }

  // The ready task to start next: beds first, then the most expensive; -1 if none.
  int next_task() const {
    int best = -1;
    for (std::size_t k = 0; k < tasks_.size(); ++k) {
      const Task& t = tasks_[k];
      if (!ready(t)) continue;
      if (best < 0) {
        best = static_cast<int>(k);
        continue;
      }
      const Task& b = tasks_[best];
      if ((t.is_bed && !b.is_bed) || (t.is_bed == b.is_bed && t.cost > b.cost)) best = static_cast<int>(k);
    }
    return best;
  }

  bool start_next() {
    const int best = next_task();
    if (best < 0) return false;
    Task& t = tasks_[best];
    fs::create_directories(t.log.parent_path());
    t.pid = spawn(t.argv, t.log);
    t.start = std::chrono::steady_clock::now();
    t.state = TaskState::running;
    ++running_;
    std::printf("        start %s (log %s)\n", t.name.c_str(), t.log.c_str());
    std::fflush(stdout);
    return true;
  }

  void finish(pid_t pid, int status) {
    for (Task& t : tasks_) {
      if (t.state != TaskState::running || t.pid != pid) continue;
      --running_;
      ++finished_;
      t.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t.start).count();
      t.exit_code =
          WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
      t.state = t.exit_code == 0 ? TaskState::done : TaskState::failed;
      if (t.exit_code == 0) {
        std::printf("[%zu/%zu] done  %s (%.0f s)\n", finished_, tasks_.size(), t.name.c_str(), t.seconds);
      } else {
        std::printf("[%zu/%zu] FAILED %s (exit %d after %.0f s): %s\n%s", finished_, tasks_.size(),
                    t.name.c_str(), t.exit_code, t.seconds, quote_command(t.argv).c_str(),
                    log_tail(t.log, 15).c_str());
      }
      std::fflush(stdout);
    }
  }

  std::vector<Task>& tasks_;
  int jobs_;
  std::size_t finished_ = 0;
  int running_ = 0;
  bool signalled_ = false;
};

} // namespace

bool run_tasks(std::vector<Task>& tasks, int jobs) {
  validate_stop.store(false);
  auto old_int = std::signal(SIGINT, validate_on_signal);
  auto old_term = std::signal(SIGTERM, validate_on_signal);
  const bool completed = Scheduler(tasks, jobs).run();
  std::signal(SIGINT, old_int);
  std::signal(SIGTERM, old_term);
  return completed;
}

} // namespace dosator::validation
