#include "dosator/process/memory_report.hpp"

#include "dosator/io/hdf5.hpp"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <malloc.h>
#include <sys/resource.h>

namespace dosator {

double peak_resident_bytes() {
  rusage u{};
  return ::getrusage(RUSAGE_SELF, &u) == 0 ? 1024.0 * static_cast<double>(u.ru_maxrss) : 0.0;
}

std::string peak_memory_line(std::size_t particles) {
  const double peak = peak_resident_bytes();
  const double per = particles > 0 ? peak / static_cast<double>(particles) : 0.0;
  char line[96];
  std::snprintf(line, sizeof line, "peak memory: %.1f MB (%.0f B per particle)", peak * 1e-6, per);
  return line;
}

void release_free_memory() {
  h5::release_free_memory();
}

namespace {

// A "VmRSS:   1234 kB" line of /proc/self/status [bytes]; 0 if absent.
double status_bytes(const std::string& key) {
  std::ifstream status("/proc/self/status");
  std::string name;
  double kib = 0.0;
  std::string unit;
  while (status >> name) {
    if (name == key) {
      status >> kib >> unit;
      return 1024.0 * kib;
    }
    status.ignore(4096, '\n');
  }
  return 0.0;
}

} // namespace

void memory_phase(const char* name) {
  static const bool enabled =
      std::getenv("DOSATOR_MEMORY_PHASES") != nullptr; // NOLINT(concurrency-mt-unsafe)
  if (!enabled) return;
  // glibc's count of the heap: bytes allocated and bytes free in its arenas (free chunks may stay resident),
  // and bytes in chunks of their own (mmap), so that the resident set can be read against the live heap.
  const struct mallinfo2 m = ::mallinfo2();
  std::fprintf(stderr,
               "memory phase %s: rss %.1f MB, peak %.1f MB; heap in use %.1f MB (%.1f MB mmapped), free in "
               "the arenas %.1f MB\n",
               name, status_bytes("VmRSS:") * 1e-6, status_bytes("VmHWM:") * 1e-6,
               static_cast<double>(m.uordblks + m.hblkhd) * 1e-6, static_cast<double>(m.hblkhd) * 1e-6,
               static_cast<double>(m.fordblks) * 1e-6);
}

} // namespace dosator
