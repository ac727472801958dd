#pragma once
// Stage-by-stage progress on stderr, shown only when stderr is a terminal and not --quiet.

#include <rectatlas/mesh/stopwatch.h>

#include <string>
#include <string_view>
#include <vector>

namespace rectatlas::cli {

//! A stage of a planned run and its share of the run's time.
struct PlannedStage {
  std::string_view prefix;  //!< stage names starting with this are this stage
  double share = 0.0;
};

class Progress {
 public:
  explicit Progress(bool quiet);
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  ~Progress();
  //! Starts a stage (`within` of it done already, with a plan); returns the seconds the previous
  //! stage took.
  double stage(const std::string& name, double within = 0.0);
  //! Shows how far the current stage is (0 … 1) and the time it has left at its rate so far
  //! (with a plan: the whole run's bar, percentage and time left).
  void fraction(double done);
  //! Plans the run: the stages in the order they come, with their shares of its time (any
  //! scale). A stage whose name starts with a planned prefix (the first from the current stage
  //! on) moves the run's bar to that stage; other names show where the bar is. The line reads
  //! `[████░░░░] 40% embedding charts (12 s, about 18 s left)`.
  void plan(std::vector<PlannedStage> stages);
  //! Shows `text` as the whole line, for a command that counts its own progress (`batch`); the
  //! next call or done() replaces it.
  void show(const std::string& text);
  //! Ends the current stage, clears the line; returns its seconds.
  double done();

 private:
  void draw(double within);

  bool enabled_;
  std::string name_;
  mesh::Stopwatch stage_time_;
  std::vector<PlannedStage> plan_;
  std::vector<double> start_;  // per planned stage, the run's fraction where it starts
  std::size_t at_ = 0;         // the planned stage the run is in (plan_.size(): none yet)
  mesh::Stopwatch run_time_;
};

}  // namespace rectatlas::cli
