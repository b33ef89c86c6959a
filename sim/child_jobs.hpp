#pragma once
// Child processes of `quadsim` itself (`quadsim tables`, `quadsim sweep --jobs`): each runs this
// program with its own arguments and writes its output to a log.

#include <functional>
#include <string>
#include <vector>

namespace quadsim::sim {

/// One child process: `self` with `args`, its standard output and error into `log`.
struct Job {
  std::string name;
  std::vector<std::string> args;
  std::string log;
  bool mission_failure_ok = false;  ///< fly: exit 3 (the mission failed) is a result, not an error
  int status = -1;                  ///< exit status once done (-1: killed or not run)
};

/// Runs the jobs, `jobs` at a time, printing a line "[label] S s: progress()" to standard error
/// every 15 s unless `quiet`, and one when each job ends. Returns the jobs that failed, each as
/// "name (exit N, log)". Throws std::runtime_error when a process cannot be started.
std::vector<std::string> runJobs(std::vector<Job>& queue, int jobs, const std::string& self,
                                 bool quiet, const std::string& label,
                                 const std::function<std::string()>& progress);

}  // namespace quadsim::sim
