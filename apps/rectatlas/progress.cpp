#include "progress.h"

#include <cstdio>

#include <unistd.h>

namespace rectatlas::cli {

Progress::Progress(bool quiet) : enabled_(!quiet && isatty(STDERR_FILENO) != 0) {}

Progress::~Progress() { done(); }

double Progress::stage(const std::string& name) {
  const double seconds = done();
  name_ = name;
  if (enabled_) {
    std::fprintf(stderr, "\r\033[K%s ...", name_.c_str());
    std::fflush(stderr);
  }
  return seconds;
}

void Progress::fraction(double done) {
  if (!enabled_ || !(done > 0.0)) return;
  const double elapsed = stage_time_.seconds();
  std::fprintf(stderr, "\r\033[K%s %3.0f%% (%.0f s left)", name_.c_str(), 100.0 * done,
               elapsed * (1.0 - done) / done);
  std::fflush(stderr);
}

void Progress::show(const std::string& text) {
  if (!enabled_) return;
  name_ = text;
  std::fprintf(stderr, "\r\033[K%s", text.c_str());
  std::fflush(stderr);
}

double Progress::done() {
  const double seconds = stage_time_.lap();
  if (enabled_ && !name_.empty()) {
    std::fprintf(stderr, "\r\033[K");
    std::fflush(stderr);
  }
  name_.clear();
  return seconds;
}

}  // namespace rectatlas::cli
