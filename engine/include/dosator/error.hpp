// Error types. InputError means the user's input is wrong (exit code 2); everything else is a failure
// of the program or the system (exit code 1).
#pragma once
#include <stdexcept>
#include <string>

namespace dosator {

class InputError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

} // namespace dosator
