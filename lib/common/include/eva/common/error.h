// eva::Error: the one error type of the library.
//
// Every function of eva that can fail because of its input (a missing or
// corrupt file, an invalid option, a grid too large for the memory budget)
// throws eva::Error with one sentence that names the file, line or field and
// the problem. Nothing else is thrown on purpose: a std::exception of another
// type is a bug. The CLI turns an eva::Error into its message on stderr and
// exit code 2.
#pragma once

#include <stdexcept>
#include <string>

namespace eva {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace eva
