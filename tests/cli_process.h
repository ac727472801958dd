#pragma once
// The CLI (RECTATLAS_CLI) as a child process the test can wait on, kill and measure, for the
// end-to-end tests of output folders and global options.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <string>
#include <vector>

namespace rectatlas::test {

//! A running rectatlas with `args`, its stdout and stderr sent to /dev/null; `env` ("NAME=value"
//! entries) is added to the environment.
class CliProcess {
 public:
  explicit CliProcess(const std::vector<std::string>& args,
                      const std::vector<std::string>& env = {}) {
    pid_ = fork();
    if (pid_ == 0) {
      for (const std::string& e : env) putenv(const_cast<char*>(e.c_str()));
      std::freopen("/dev/null", "w", stdout);
      std::freopen("/dev/null", "w", stderr);
      std::vector<char*> argv = {const_cast<char*>(RECTATLAS_CLI)};
      for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      execv(RECTATLAS_CLI, argv.data());
      _exit(127);
    }
  }
  CliProcess(const CliProcess&) = delete;
  CliProcess& operator=(const CliProcess&) = delete;
  ~CliProcess() {
    if (pid_ > 0 && !waited_) {
      kill(pid_, SIGKILL);
      wait();
    }
  }
  pid_t pid() const { return pid_; }
  //! Whether it is still running (not yet waited on).
  bool running() {
    if (waited_) return false;
    int status = 0;
    const pid_t r = wait4(pid_, &status, WNOHANG, &usage_);
    if (r == 0) return true;
    waited_ = true;
    status_ = status;
    return false;
  }
  //! Waits for it; its exit code, or 128 + the signal that ended it.
  int wait() {
    if (!waited_) {
      int status = 0;
      wait4(pid_, &status, 0, &usage_);
      waited_ = true;
      status_ = status;
    }
    return WIFEXITED(status_) ? WEXITSTATUS(status_) : 128 + WTERMSIG(status_);
  }
  //! Its peak resident memory in KiB, once waited on (the kernel's count, as `time -v`'s).
  long max_rss_kib() const { return usage_.ru_maxrss; }

 private:
  pid_t pid_ = -1;
  bool waited_ = false;
  int status_ = 0;
  rusage usage_{};
};

}  // namespace rectatlas::test
