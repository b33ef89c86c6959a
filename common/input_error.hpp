#pragma once
// The one error type for bad input anywhere in quadsim: a configuration value out of range, a
// malformed world or configuration file, a bad command-line value. The command-line program
// exits with code 2 for it (1 is kept for internal errors).

#include <stdexcept>

namespace quadsim {

/// Bad input. what() is one line naming where the input came from and what is wrong, e.g.
/// "FILE:LINE:COL: KEY: problem" for a file or "planner.local.knot_span_s: 5 is outside
/// [0.02, 2] (s, ...)" for a parameter. A std::invalid_argument, so that code catching the
/// standard type catches it too.
class InputError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

}  // namespace quadsim
