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
