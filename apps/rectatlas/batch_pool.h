#pragma once
// The child processes of `rectatlas batch`: each mesh is made by its own process, so that one
// crash, out-of-memory kill or hang stops only that mesh.

#include <csignal>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace rectatlas::cli {

//! How one child ended.
struct ChildResult {
  int exit_code = 0;        //!< its exit status when it exited
  int signal = 0;           //!< the signal that killed it, or 0
  bool timed_out = false;   //!< killed (SIGKILL) for running past the timeout
  double seconds = 0.0;     //!< wall time from its start to its end
  std::string stderr_text;  //!< what it wrote on stderr (the last MiBs of a very long text)
};

//! What the pool is told while it runs; each callback may be empty.
struct PoolCallbacks {
  //! A child ended (called in the order they end).
  std::function<void(std::size_t job, const ChildResult&)> done;
  //! About once a second and after each end, for a progress line.
  std::function<void()> tick;
};

//! Runs `binary` once per entry of `jobs` (its whole argv, argv[0] included), at most `parallel` at
//! once, with stdout on /dev/null and stderr read through a pipe. A child running past
//! `timeout_seconds` (> 0) is killed. On Linux each child is killed when this process dies.
//! Stops launching once `*interrupted` is set (a SIGINT handler's flag), kills the children
//! still running without reporting them, and returns false; true when every job ran.
bool run_children(const std::string& binary, const std::vector<std::vector<std::string>>& jobs,
                  int parallel, double timeout_seconds,
                  const volatile std::sig_atomic_t* interrupted, const PoolCallbacks& callbacks);

}  // namespace rectatlas::cli
