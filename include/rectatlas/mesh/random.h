#pragma once
//! \file random.h
//! \brief Counter-based random numbers: a value from a seed and an index alone, so that what a
//! sample, a vertex or a face gets does not depend on the thread or the order that asks.

#include <cstdint>

namespace rectatlas::mesh {

//! A uniform number in [0, 1) from the seed and an index (the splitmix64 finalizer).
inline double uniform(std::uint64_t seed, std::uint64_t index) {
  std::uint64_t z = seed * 0x9E3779B97F4A7C15ULL + index + 0x632BE59BD9B4E019ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * 0x1.0p-53;
}

}  // namespace rectatlas::mesh
