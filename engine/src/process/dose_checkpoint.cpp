#include "dosator/process/dose_checkpoint.hpp"

#include "dosator/error.hpp"

#include <map>
#include <utility>

namespace dosator {

void write_checkpoint(const DoseCheckpoint& ck, const Simulation::State& state, const Trace& partial) {
  write_state(ck.state, state, {{"config", ck.config_text}, {"bed", ck.bed}}, {});
  write_trace(ck.trace, partial);
}

ResumePoint read_checkpoint(const DoseCheckpoint& ck) {
  std::map<std::string, std::string> text;
  ResumePoint r;
  r.state = read_state(ck.state, &text, nullptr);
  if (text["config"] != ck.config_text || text["bed"] != ck.bed)
    throw InputError(ck.state.string() + ": the checkpoint was written by a different configuration or bed; "
                                         "start without --resume");
  r.partial = read_trace(ck.trace);
  auto it = r.partial.number_attributes.find("steps");
  if (it == r.partial.number_attributes.end() || static_cast<long>(it->second) != r.state.steps)
    throw InputError(ck.trace.string() + ": the partial trace does not belong to the checkpoint " +
                     ck.state.string() + " (different step count); start without --resume");
  return r;
}

} // namespace dosator
