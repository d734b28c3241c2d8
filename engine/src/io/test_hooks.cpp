#include "dosator/io/test_hooks.hpp"

#include <csignal>
#include <cstdlib>
#include <map>
#include <mutex>

namespace dosator {

void test_kill_point(const std::string& point) {
  static const char* const request = std::getenv("DOSATOR_TEST_KILL_AT"); // NOLINT(concurrency-mt-unsafe)
  if (request == nullptr) return;
  static std::mutex mutex;
  static std::map<std::string, long> passes;
  const std::string spec = request;
  const std::size_t colon = spec.rfind(':');
  if (colon == std::string::npos || spec.compare(0, colon, point) != 0) return;
  const std::lock_guard<std::mutex> lock(mutex);
  if (++passes[point] == std::atol(spec.c_str() + colon + 1)) std::raise(SIGKILL);
}

} // namespace dosator
