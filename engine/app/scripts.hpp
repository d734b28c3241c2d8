// Where the program finds its Python plot scripts (engine/scripts/, installed as share/dosator/scripts).
#pragma once
#include <filesystem>

namespace dosator::app {

// $DOSATOR_SCRIPT_DIR/<name> if that variable is set, else <prefix>/share/dosator/scripts/<name> beside an
// installed program (cmake --install), else the source tree's engine/scripts/<name> (a program in its build
// tree).
std::filesystem::path script_path(const char* name);

} // namespace dosator::app
