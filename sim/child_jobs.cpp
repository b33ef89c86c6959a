#include "sim/child_jobs.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <map>
#include <stdexcept>
#include <thread>

namespace quadsim::sim {
namespace {

pid_t start(const Job& job, const std::string& self) {
  const pid_t pid = fork();
  if (pid != 0) return pid;
  // child: output to the log, then this program with the job's arguments
  const int fd = open(job.log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd >= 0) {
    dup2(fd, 1);
    dup2(fd, 2);
    close(fd);
  }
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(self.c_str()));
  for (const std::string& a : job.args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  execv(self.c_str(), argv.data());
  _exit(127);
}

}  // namespace

std::vector<std::string> runJobs(std::vector<Job>& queue, int jobs, const std::string& self,
                                 bool quiet, const std::string& label,
                                 const std::function<std::string()>& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto seconds = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  std::map<pid_t, size_t> running;
  size_t next = 0, done = 0;
  double next_progress = 15;
  std::vector<std::string> failed;
  while (done < queue.size()) {
    while (static_cast<int>(running.size()) < jobs && next < queue.size()) {
      const pid_t pid = start(queue[next], self);
      if (pid < 0) throw std::runtime_error(label + ": fork failed");
      running[pid] = next++;
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, WNOHANG);
    if (pid < 0) throw std::runtime_error(label + ": waitpid failed");
    if (pid == 0) {
      // all running: a progress line now and then
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
      if (!quiet && seconds() >= next_progress) {
        std::fprintf(stderr, "[%s] %.0f s: %s\n", label.c_str(), seconds(), progress().c_str());
        next_progress += 15;
      }
      continue;
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    Job& job = queue[it->second];
    running.erase(it);
    ++done;
    job.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    const bool ok = job.status == 0 || (job.mission_failure_ok && job.status == 3);
    if (!ok)
      failed.push_back(job.name + " (exit " + std::to_string(job.status) + ", " + job.log + ")");
    if (!quiet)
      std::fprintf(stderr, "[%s] %zu/%zu done after %.0f s: %s%s\n", label.c_str(), done,
                   queue.size(), seconds(), job.name.c_str(), ok ? "" : " FAILED");
  }
  return failed;
}

}  // namespace quadsim::sim
