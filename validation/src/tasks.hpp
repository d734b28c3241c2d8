// The suite's beds and runs as child `dosator` processes (private to dosator_validation). OpenMP's thread
// count is per process, so independent runs in parallel are separate processes, each with --threads.
#pragma once
#include <chrono>
#include <cstddef>
#include <filesystem>
#include <string>
#include <sys/types.h>
#include <vector>

namespace dosator::validation {

enum class TaskState { pending, running, done, failed, reused };

struct Task {
  bool is_bed = false;
  std::string name;
  std::vector<std::string> argv;
  std::filesystem::path log, output;
  int dependency = -1; // index of the bed task a run needs
  double cost = 0;          // particle-steps still to compute (a resumed run: after its checkpoint)
  long resumed_at_step = 0; // a run resumed from a checkpoint: the checkpoint's step
  TaskState state = TaskState::pending;
  pid_t pid = -1;
  std::chrono::steady_clock::time_point start;
  double seconds = 0;
  int exit_code = 0;
};

// The command as a shell would take it (arguments with blanks or quotes in single quotes).
std::string quote_command(const std::vector<std::string>& argv);
// Starts argv[0] with stdout and stderr into `log`, stdin closed.
pid_t spawn(const std::vector<std::string>& argv, const std::filesystem::path& log);
// Waits for a child; true if it exited with 0.
bool wait_succeeded(pid_t pid);
// The last `lines` lines of a log, indented for the summary.
std::string log_tail(const std::filesystem::path& log, std::size_t lines);

// True if `output` (a bed or trace file) exists and was written from this configuration (same keys and
// values, comments and number layout aside: same_configuration, io/config.hpp), as its root attribute
// `attribute` records it ("config"; a dose trace also records its bed's as "bed_config").
bool written_from(const std::filesystem::path& output, const std::string& config,
                  const char* attribute = "config");
// A dose's trace is complete once its checkpoint is gone (the dose removes it at the end) and it is not
// marked "partial".
bool complete_trace(const std::filesystem::path& trace);
// A dose task (argv ends with its options) on a bed that is not recomputed (`allowed`): reused when its trace
// is complete and written from `config`, resumed (--resume appended) when its checkpoint was written from it
// (the dose itself checks the checkpoint against the bed's content).
void reuse_or_resume(Task& dose, const std::string& config, bool allowed);
// A bed task (argv ends with its options) with reuse `allowed`: reused when the bed was written from
// `config`, resumed (--resume appended) when its checkpoint (`dosator bed`, <bed>.checkpoint.h5) was written
// from it.
void reuse_or_resume_bed(Task& bed, const std::string& config, bool allowed);
// The step a dose checkpoint was written at (its partial trace's `steps`); 0 if it cannot be read (the run
// itself then says why when it resumes).
long checkpoint_step(const std::filesystem::path& checkpoint);

// What a command that runs tasks (calibrate, study) settles from its options before anything runs.
struct JobSettings {
  std::filesystem::path work, report, program; // absolute
  int threads = 1, jobs = 1;                   // threads per job: --threads, or cores / jobs
  bool reuse = true;                           // not --fresh
};
// InputError for --jobs < 1 or --threads < 0; work = `work` or default_work, report = `report` or
// <work>/report, program = `program` or this executable.
JobSettings settle_jobs(const std::filesystem::path& work, const std::filesystem::path& default_work,
                        const std::filesystem::path& report, const std::filesystem::path& program, int jobs,
                        int threads, bool fresh);

// Runs the tasks, at most `jobs` at once: beds first, then the ready runs, the most expensive first. SIGINT
// and SIGTERM (handled while it runs) stop the running children, which write checkpoints. Returns false if
// interrupted.
bool run_tasks(std::vector<Task>& tasks, int jobs);

} // namespace dosator::validation
