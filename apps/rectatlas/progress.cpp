#include "progress.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <unistd.h>

namespace rectatlas::cli {

Progress::Progress(bool quiet) : enabled_(!quiet && isatty(STDERR_FILENO) != 0) {}

Progress::~Progress() { done(); }

void Progress::plan(std::vector<PlannedStage> stages) {
  plan_ = std::move(stages);
  double total = 0.0;
  for (const PlannedStage& s : plan_) total += s.share;
  start_.clear();
  double sum = 0.0;
  for (PlannedStage& s : plan_) {
    start_.push_back(sum);
    s.share /= total;
    sum += s.share;
  }
  at_ = plan_.size();
  run_time_ = mesh::Stopwatch();
}

double Progress::stage(const std::string& name, double within) {
  const double seconds = done();
  name_ = name;
  // The first planned stage from the current one on that the name starts with: a name that
  // comes again after others (a second "writing") is the next stage of that name.
  for (std::size_t i = at_ == plan_.size() ? 0 : at_; i < plan_.size(); ++i)
    if (name.starts_with(plan_[i].prefix)) {
      at_ = i;
      break;
    }
  if (!enabled_) return seconds;
  if (plan_.empty()) {
    std::fprintf(stderr, "\r\033[K%s ...", name_.c_str());
    std::fflush(stderr);
  } else {
    draw(std::clamp(within, 0.0, 1.0));
  }
  return seconds;
}

void Progress::fraction(double done) {
  if (!enabled_ || !(done > 0.0)) return;
  if (!plan_.empty()) {
    draw(std::min(done, 1.0));
    return;
  }
  const double elapsed = stage_time_.seconds();
  std::fprintf(stderr, "\r\033[K%s %3.0f%% (%.0f s left)", name_.c_str(), 100.0 * done,
               elapsed * (1.0 - done) / done);
  std::fflush(stderr);
}

void Progress::draw(double within) {
  const double run =
      at_ < plan_.size() ? std::min(1.0, start_[at_] + within * plan_[at_].share) : 0.0;
  constexpr int kWidth = 24;
  const long full = std::lround(run * kWidth);
  std::string bar;
  for (int i = 0; i < kWidth; ++i) bar += i < full ? "\u2588" : "\u2591";
  const double elapsed = run_time_.seconds();
  // The time left at the run's rate so far, once there is a rate to go by.
  const std::string left =
      run > 0.02 ? fmt::format(", about {:.0f} s left", elapsed * (1.0 - run) / run) : "";
  std::fprintf(stderr, "\r\033[K[%s] %3.0f%% %s (%.0f s%s)", bar.c_str(), 100.0 * run,
               name_.c_str(), elapsed, left.c_str());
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
