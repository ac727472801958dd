#include "batch_pool.h"

#include <rectatlas/mesh/error.h>

#include <fmt/format.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <deque>

#include <fcntl.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>
#ifdef __linux__
#include <sys/prctl.h>
#endif

namespace rectatlas::cli {
namespace {

using Clock = std::chrono::steady_clock;

// The stderr kept of a child: warnings and the last error line are what the batch reads; an
// endless stream of output must not fill the parent's memory.
constexpr std::size_t kMaxStderr = std::size_t{4} << 20;

struct Running {
  std::size_t job = 0;
  pid_t pid = -1;
  int fd = -1;  // the read end of its stderr pipe, -1 once closed
  Clock::time_point start;
  bool timed_out = false;
  std::string err;
};

// Everything the child needs is made before fork(): between fork() and exec() only
// async-signal-safe calls.
pid_t spawn(const std::string& binary, const std::vector<std::string>& args, int& read_fd) {
  std::vector<char*> argv(args.size() + 1, nullptr);
  for (std::size_t k = 0; k < args.size(); ++k) argv[k] = const_cast<char*>(args[k].c_str());
  int fds[2];
  // Close-on-exec: the other children must not hold this pipe open.
  if (pipe2(fds, O_CLOEXEC) != 0)
    throw Error(fmt::format("cannot make a pipe: {}", std::strerror(errno)));
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) {
    const int err = errno;
    close(fds[0]);
    close(fds[1]);
    throw Error(fmt::format("cannot start a child process: {}", std::strerror(err)));
  }
  if (pid == 0) {
#ifdef __linux__
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(127);  // the parent died before prctl()
#else
    (void)parent;
#endif
    const int null = open("/dev/null", O_WRONLY);
    if (null < 0 || dup2(null, STDOUT_FILENO) < 0 || dup2(fds[1], STDERR_FILENO) < 0) _exit(127);
    execv(binary.c_str(), argv.data());
    _exit(127);
  }
  close(fds[1]);
  fcntl(fds[0], F_SETFL, fcntl(fds[0], F_GETFL) | O_NONBLOCK);
  read_fd = fds[0];
  return pid;
}

// Reads what is there; closes the pipe at its end.
void drain(Running& r) {
  char buffer[4096];
  while (r.fd >= 0) {
    const ssize_t n = read(r.fd, buffer, sizeof buffer);
    if (n > 0) {
      r.err.append(buffer, static_cast<std::size_t>(n));
      if (r.err.size() > kMaxStderr) r.err.erase(0, r.err.size() - kMaxStderr / 2);
    } else if (n < 0 && errno == EINTR) {
      continue;
    } else {
      if (n == 0 || (errno != EAGAIN && errno != EWOULDBLOCK)) {
        close(r.fd);
        r.fd = -1;
      }
      return;
    }
  }
}

ChildResult result_of(Running& r, int status) {
  ChildResult result;
  result.seconds = std::chrono::duration<double>(Clock::now() - r.start).count();
  result.timed_out = r.timed_out;
  if (WIFEXITED(status)) result.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) result.signal = WTERMSIG(status);
  result.stderr_text = std::move(r.err);
  return result;
}

void kill_and_reap(Running& r) {
  kill(r.pid, SIGKILL);
  int status = 0;
  while (waitpid(r.pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (r.fd >= 0) close(r.fd);
  r.fd = -1;
}

}  // namespace

bool run_children(const std::string& binary, const std::vector<std::vector<std::string>>& jobs,
                  int parallel, double timeout_seconds,
                  const volatile std::sig_atomic_t* interrupted, const PoolCallbacks& callbacks) {
  const auto stop = [interrupted] { return interrupted != nullptr && *interrupted != 0; };
  std::deque<Running> running;
  std::size_t next = 0;
  Clock::time_point last_tick = Clock::now();
  const auto kill_all = [&running] {
    for (Running& r : running) kill_and_reap(r);
    running.clear();
  };
  try {
    while (next < jobs.size() || !running.empty()) {
      if (stop()) {
        kill_all();
        return false;
      }
      while (next < jobs.size() && static_cast<int>(running.size()) < parallel) {
        Running r;
        r.job = next;
        r.start = Clock::now();
        r.pid = spawn(binary, jobs[next], r.fd);
        running.push_back(std::move(r));
        ++next;
      }
      std::vector<pollfd> fds;
      for (const Running& r : running)
        if (r.fd >= 0) fds.push_back({r.fd, POLLIN, 0});
      // A short wait also bounds how late a timeout, a SIGINT or a child that closed its stderr
      // early is seen.
      if (poll(fds.data(), fds.size(), 100) < 0 && errno != EINTR)
        throw Error(fmt::format("poll failed: {}", std::strerror(errno)));
      bool ended = false;
      for (auto it = running.begin(); it != running.end();) {
        // A Ctrl-C reaches the children too: one it killed is not a crash but undone work.
        if (stop()) break;
        drain(*it);
        int status = 0;
        const pid_t w = waitpid(it->pid, &status, WNOHANG);
        if (w == 0) {
          const double seconds = std::chrono::duration<double>(Clock::now() - it->start).count();
          if (timeout_seconds > 0.0 && seconds > timeout_seconds && !it->timed_out) {
            it->timed_out = true;
            kill(it->pid, SIGKILL);
          }
          ++it;
          continue;
        }
        if (w < 0 && errno == EINTR) {
          ++it;
          continue;
        }
        // Ended (or, w < 0, not our child any more: reported as an internal failure).
        if (w < 0) status = 1 << 8;
        if (it->fd >= 0) {
          fcntl(it->fd, F_SETFL, fcntl(it->fd, F_GETFL) & ~O_NONBLOCK);
          drain(*it);
          if (it->fd >= 0) close(it->fd);
          it->fd = -1;
        }
        const ChildResult result = result_of(*it, status);
        const std::size_t job = it->job;
        it = running.erase(it);
        if (result.signal == SIGINT && stop()) continue;
        ended = true;
        if (callbacks.done) callbacks.done(job, result);
      }
      if (callbacks.tick && (ended || Clock::now() - last_tick > std::chrono::seconds(1))) {
        last_tick = Clock::now();
        callbacks.tick();
      }
    }
  } catch (...) {
    kill_all();
    throw;
  }
  return true;
}

}  // namespace rectatlas::cli
