#pragma once
// The thread count the commands hand to the library.

#include <tbb/info.h>

#include <algorithm>

namespace rectatlas::cli {

//! `--threads N` as the library gets it: 0 (all cores) as it is, more than the cores oneTBB
//! may use cut down to them. oneTBB never runs more anyway, but it says so on stderr, whatever
//! --quiet says; the results never depend on the count.
inline int usable_threads(int requested) {
  return requested > 0 ? std::min(requested, tbb::info::default_concurrency()) : requested;
}

}  // namespace rectatlas::cli
