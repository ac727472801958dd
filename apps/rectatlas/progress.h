#pragma once
// Stage-by-stage progress on stderr, shown only when stderr is a terminal and not --quiet.

#include <rectatlas/mesh/stopwatch.h>

#include <string>

namespace rectatlas::cli {

class Progress {
 public:
  explicit Progress(bool quiet);
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  ~Progress();
  //! Starts a stage; returns the seconds the previous stage took.
  double stage(const std::string& name);
  //! Shows how far the current stage is (0 … 1) and the time it has left at its rate so far.
  void fraction(double done);
  //! Shows `text` as the whole line, for a command that counts its own progress (`batch`); the
  //! next call or done() replaces it.
  void show(const std::string& text);
  //! Ends the current stage, clears the line; returns its seconds.
  double done();

 private:
  bool enabled_;
  std::string name_;
  mesh::Stopwatch stage_time_;
};

}  // namespace rectatlas::cli
