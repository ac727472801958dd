#pragma once
//! \file parallel.h
//! \brief The library's parallel loops: the concurrency of its tbb::task_arenas, and the one
//! shape of tbb::parallel_for it uses (an index loop over a blocked range).

#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cstddef>
#include <utility>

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

//! fn() in a task arena of arena_threads(threads), for a call that needs the arena once; returns
//! what fn returns. A caller that runs several loops keeps one tbb::task_arena instead: each
//! arena starts its own workers.
template <class Fn>
auto in_arena(int threads, Fn&& fn) {
  tbb::task_arena arena(arena_threads(threads));
  return arena.execute(std::forward<Fn>(fn));
}

//! body(begin, end) on chunks that together cover [first, last) once each, as tbb::parallel_for
//! splits tbb::blocked_range<I>(first, last, grain) under its default (auto) partitioner, in the
//! current task arena: for a body that keeps scratch per chunk. A chunk may be longer than
//! `grain` (the partitioner stops splitting where the threads have work), never split below it.
template <class I, class Fn>
void parallel_for_chunks(I first, I last, std::size_t grain, Fn&& body) {
  tbb::parallel_for(tbb::blocked_range<I>(first, last, grain),
                    [&body](const tbb::blocked_range<I>& r) { body(r.begin(), r.end()); });
}

//! body(i) for every i in [first, last), chunked as parallel_for_chunks() does. The body is a
//! template parameter, inlined into the loop over each chunk (no call through a pointer per i).
//! The results of rectatlas do not depend on the chunks; `grain` sets only the speed.
template <class I, class Fn>
void parallel_for(I first, I last, std::size_t grain, Fn&& body) {
  tbb::parallel_for(tbb::blocked_range<I>(first, last, grain),
                    [&body](const tbb::blocked_range<I>& r) {
                      for (I i = r.begin(); i != r.end(); ++i) body(i);
                    });
}

//! parallel_for() over [0, n).
template <class I, class Fn>
void parallel_for(I n, std::size_t grain, Fn&& body) {
  mesh::parallel_for(I{0}, n, grain, std::forward<Fn>(body));
}

}  // namespace rectatlas::mesh
