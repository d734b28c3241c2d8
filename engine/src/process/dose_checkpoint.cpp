#include "dosator/process/dose_checkpoint.hpp"

#include "dosator/error.hpp"
#include "dosator/io/state_file.hpp"

#include <algorithm>
#include <csignal>
#include <cstdlib>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace dosator {

namespace {

constexpr const char* partial_trace_group = "partial_trace";

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    lines.push_back(line);
  return lines;
}

// "line 3: `dt = 1e-7` in the checkpoint, `dt = 2e-7` now": the first line where two texts differ.
std::string first_difference(const std::string& saved, const std::string& now) {
  const std::vector<std::string> a = lines_of(saved), b = lines_of(now);
  std::size_t k = 0;
  while (k < a.size() && k < b.size() && a[k] == b[k])
    ++k;
  // One text goes on past the other's end: name its first non-empty extra line (the "# --set" lines that
  // configuration_text appends follow a blank line).
  const std::vector<std::string>& longer = a.size() > b.size() ? a : b;
  if (k == std::min(a.size(), b.size()))
    while (k + 1 < longer.size() && longer[k].empty())
      ++k;
  const auto quoted = [k](const std::vector<std::string>& l) {
    return k < l.size() ? "`" + l[k] + "`" : std::string("no such line");
  };
  return "line " + std::to_string(k + 1) + ": " + quoted(a) + " in the checkpoint, " + quoted(b) + " now";
}

void check_bed(const DoseCheckpoint& ck, std::map<std::string, std::string>& text) {
  const std::string& digest = text["bed_digest"];
  if (digest.empty())
    throw InputError(ck.file.string() + ": the checkpoint has no bed digest (written by an older dosator); "
                                        "start without --resume");
  if (digest == ck.bed_digest.hex()) return; // the same bed, wherever it lies now
  throw InputError(ck.file.string() + ": the checkpoint was written for the bed " + text["bed"] +
                   " (content digest " + digest + "), but --bed " + ck.bed + " has other content (digest " +
                   ck.bed_digest.hex() + "): a different bed" +
                   (text["bed"] == ck.bed ? " at the same path" : "") +
                   "; give the original bed, or start without --resume");
}

// S: a Simulation (read in place) or a Simulation::State (write_state has both).
template <class S>
void write_checkpoint_of(const DoseCheckpoint& ck, const S& state, const Trace& partial) {
  const std::map<std::string, std::string> text{
      {"config", ck.config_text}, {"bed", ck.bed}, {"bed_digest", ck.bed_digest.hex()}};
  write_state(
      ck.file, state, text, {},
      [&](const h5::Group& root) { write_trace_group(root, partial_trace_group, partial, ck.file); },
      h5::Storage::plain); // read once at most, sealed: no compression (hdf5.hpp, Storage)
}

} // namespace

void write_checkpoint(const DoseCheckpoint& ck, const Simulation& sim, const Trace& partial) {
  write_checkpoint_of(ck, sim, partial);
}

void write_checkpoint(const DoseCheckpoint& ck, const Simulation::State& state, const Trace& partial) {
  write_checkpoint_of(ck, state, partial);
}

Simulation::State read_checkpoint_state(const std::filesystem::path& file, const std::string& config_text,
                                        std::map<std::string, std::string>* text,
                                        std::map<std::string, double>* numbers, const StateFileExtra& extra) {
  std::error_code ec;
  if (!std::filesystem::exists(file, ec))
    throw InputError(file.string() + ": no checkpoint to resume from (the run ended, or was stopped before "
                                     "its first checkpoint); start without --resume");
  std::map<std::string, std::string> own;
  std::map<std::string, std::string>& t = text != nullptr ? *text : own;
  Simulation::State state = read_state(file, &t, numbers, extra);
  if (t["config"] != config_text)
    throw InputError(file.string() + ": the checkpoint was written by a different configuration (" +
                     first_difference(t["config"], config_text) + "); start without --resume");
  return state;
}

ResumePoint read_checkpoint(const DoseCheckpoint& ck) {
  std::map<std::string, std::string> text;
  ResumePoint r;
  std::string partial_error; // reported after the configuration and the bed: those say more
  r.state = read_checkpoint_state(ck.file, ck.config_text, &text, nullptr, [&](const h5::Group& root) {
    try {
      r.partial = read_trace_group(root, partial_trace_group, ck.file);
    } catch (const InputError& e) {
      partial_error = e.what();
    }
  });
  check_bed(ck, text);
  if (!partial_error.empty()) throw InputError(partial_error + "; start without --resume");
  auto it = r.partial.number_attributes.find("steps");
  if (it == r.partial.number_attributes.end() || static_cast<long>(it->second) != r.state.steps)
    throw InputError(ck.file.string() + ": /" + partial_trace_group +
                     " does not end at the checkpoint's step " + std::to_string(r.state.steps) +
                     "; start without --resume");
  return r;
}

} // namespace dosator
