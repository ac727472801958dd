#pragma once
//! \file stopwatch.h
//! \brief Wall-clock seconds for the stats and reports (steady_clock: never jumps with the date).

#include <chrono>

namespace rectatlas::mesh {

//! Started when made; copies share the start.
class Stopwatch {
 public:
  //! Seconds since the start.
  double seconds() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }
  //! Starts again from now.
  void restart() { start_ = Clock::now(); }
  //! The seconds since the start, and starts again from the same instant: consecutive laps add
  //! up to the whole time, with nothing lost between them.
  double lap() {
    const Clock::time_point now = Clock::now();
    const double s = std::chrono::duration<double>(now - start_).count();
    start_ = now;
    return s;
  }

 private:
  using Clock = std::chrono::steady_clock;
  Clock::time_point start_ = Clock::now();
};

}  // namespace rectatlas::mesh
