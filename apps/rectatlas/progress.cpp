#include "progress.h"

#include <cstdio>

#include <unistd.h>

namespace rectatlas::cli {

Progress::Progress(bool quiet)
    : enabled_(!quiet && isatty(STDERR_FILENO) != 0), start_(std::chrono::steady_clock::now()) {}

Progress::~Progress() { done(); }

double Progress::stage(const std::string& name) {
  const double seconds = done();
  name_ = name;
  start_ = std::chrono::steady_clock::now();
  if (enabled_) {
    std::fprintf(stderr, "\r\033[K%s ...", name_.c_str());
    std::fflush(stderr);
  }
  return seconds;
}

double Progress::done() {
  const auto now = std::chrono::steady_clock::now();
  const double seconds = std::chrono::duration<double>(now - start_).count();
  if (enabled_ && !name_.empty()) {
    std::fprintf(stderr, "\r\033[K");
    std::fflush(stderr);
  }
  name_.clear();
  start_ = now;
  return seconds;
}

}  // namespace rectatlas::cli
