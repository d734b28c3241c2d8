#include "scripts.hpp"

#include <cstdlib>
#include <system_error>

#ifndef DOSATOR_SCRIPT_DIR
#define DOSATOR_SCRIPT_DIR ""
#endif

namespace dosator::app {

std::filesystem::path script_path(const char* name) {
  namespace fs = std::filesystem;
  if (const char* dir = std::getenv("DOSATOR_SCRIPT_DIR")) return fs::path(dir) / name;
  const fs::path source = fs::path(DOSATOR_SCRIPT_DIR) / name;
  std::error_code ec;
  const fs::path installed = fs::read_symlink("/proc/self/exe", ec).parent_path().parent_path() / "share" /
                             "dosator" / "scripts" / name;
  return !ec && fs::exists(installed) ? installed : source;
}

} // namespace dosator::app
