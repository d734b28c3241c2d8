// The process's resident memory, for issue 15's bytes per particle at peak: the peak as the programs print
// it ("peak memory: X MB (Y B per particle)"), and phase marks for finding where a run's peak lies.
#pragma once
#include <cstddef>
#include <string>

namespace dosator {

// The process's peak resident set so far [bytes] (getrusage: ru_maxrss is in KiB on Linux); 0 if unknown.
double peak_resident_bytes();

// "peak memory: X MB (Y B per particle)" for `particles` particles (the line `dosator step` and `dosator
// dose` print at their end).
std::string peak_memory_line(std::size_t particles);

// Gives the heap's free memory back to the system (h5::release_free_memory: HDF5's free lists, then glibc's
// malloc_trim). After a file is read, its freed buffers stay resident in the heap otherwise, and the buffers
// allocated later (a checkpoint's) are mapped beside them instead of reusing them: the run's peak would
// hold both.
void release_free_memory();

// With DOSATOR_MEMORY_PHASES set (any value): one line on stderr, "memory phase <name>: rss X MB, peak Y MB;
// heap in use Z MB (M MB mmapped), free in the arenas F MB" (VmRSS and VmHWM of /proc/self/status, glibc's
// mallinfo2). Nothing otherwise; a debugging aid, not an output.
void memory_phase(const char* name);

} // namespace dosator
