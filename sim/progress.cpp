#include "sim/progress.hpp"

#include <cstdio>

namespace quadsim::sim {
namespace {
bool line_open = false;  // a progress line without its newline is on stderr
}  // namespace

void printProgress(const std::string& text) {
  std::fprintf(stderr, "\r%s", text.c_str());
  std::fflush(stderr);
  line_open = true;
}

void endProgressLine() {
  if (!line_open) return;
  std::fputc('\n', stderr);
  line_open = false;
}

}  // namespace quadsim::sim
