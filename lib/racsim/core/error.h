#pragma once
// Error types. InputError is bad user input (scenario or options): the CLI maps
// it to exit status 2. Anything else escaping to main is exit status 1.

#include <stdexcept>
#include <string>

namespace racsim {

/// A problem with the user's input. what() is the full message, already
/// prefixed with the location ("file:line:column: key.path: ...").
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace racsim
