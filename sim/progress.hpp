#pragma once
// The command line's progress line: one line on stderr rewritten in place, which whatever is
// printed next to stderr ends first, so that an error message starts on a line of its own.

#include <string>

namespace quadsim::sim {

/// Rewrites the progress line with `text` ("\r" + text, flushed).
void printProgress(const std::string& text);
/// Ends an open progress line with a newline; nothing when none is open.
void endProgressLine();

}  // namespace quadsim::sim
