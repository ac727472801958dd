#pragma once
// The concurrency the library's tbb::task_arenas are made with.

#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cstddef>

namespace rectatlas::mesh {

//! An options struct's `threads` as a tbb::task_arena's concurrency: 0 (all cores) is
//! tbb::task_arena::automatic, and a count above what oneTBB may run (the cores, or a
//! tbb::global_control's max_allowed_parallelism) is cut down to that. oneTBB never runs more
//! anyway, but it says so on stderr ("TBB Warning: The number of workers is currently limited
//! to ..."), and a library does not print; no result of rectatlas depends on the count.
inline int arena_threads(int requested) {
  if (requested <= 0) return tbb::task_arena::automatic;
  const std::size_t allowed =
      tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism);
  return static_cast<int>(std::min(static_cast<std::size_t>(requested), allowed));
}

}  // namespace rectatlas::mesh
