#include "bench/bench.hpp"
#include "sim/outputs.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <thread>

#ifndef QUADSIM_SOURCE_DIR
#define QUADSIM_SOURCE_DIR "."
#endif

namespace quadsim::bench {
namespace {

std::string cpuModel() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown";
}

}  // namespace

nlohmann::json preamble(const std::string& name) {
  return {
      {"benchmark", name},
      {"machine", {{"cpu", cpuModel()}, {"cores", std::thread::hardware_concurrency()}}},
      {"commit", sim::sourceCommit()},
#ifdef NDEBUG
      {"build", "release"},
#else
      {"build", "debug (figures are not representative)"},
#endif
  };
}

int writeReport(const std::string& path, const nlohmann::json& report) {
  std::ofstream out(path);
  out << report.dump(2) << "\n";
  if (!out) {
    std::fprintf(stderr, "quadsim: error: %s: write failed\n", path.c_str());
    return 2;
  }
  std::printf("%s\n", report.dump(2).c_str());
  return 0;
}

}  // namespace quadsim::bench
