#pragma once
// Seeded noise for the smoothing test and the denoising benchmark: the same numbers on every
// platform, unlike std::normal_distribution.

#include <cmath>
#include <cstdint>
#include <numbers>

namespace rectatlas::test {

//! A standard normal number from an index (splitmix64 finalizer, Box–Muller).
inline double gauss(std::uint64_t index) {
  const auto uniform = [](std::uint64_t z) {
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    z ^= z >> 31;
    return (static_cast<double>(z >> 11) + 0.5) * 0x1.0p-53;
  };
  const double u = uniform(2 * index * 0x9E3779B97F4A7C15ULL + 1);
  const double v = uniform((2 * index + 1) * 0x9E3779B97F4A7C15ULL + 7);
  return std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * std::numbers::pi * v);
}

}  // namespace rectatlas::test
