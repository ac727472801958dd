#pragma once
// The thread count the commands hand to the library.

#include <rectatlas/mesh/parallel.h>

namespace rectatlas::cli {

//! `--threads N` as the library gets it: 0 (all cores) as it is, more than the cores oneTBB
//! may use cut down to them (mesh::arena_threads), also for the CLI's own arena. oneTBB never
//! runs more anyway, but it says so on stderr, whatever --quiet says; the results never depend
//! on the count.
inline int usable_threads(int requested) {
  return requested > 0 ? mesh::arena_threads(requested) : requested;
}

}  // namespace rectatlas::cli
