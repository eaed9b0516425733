#pragma once
//! \file progress.hpp
//! Progress of a long run: a bar redrawn in place on a terminal, plain lines now and then
//! otherwise (a log file, a CI job). It counts steps; it reads no clock.

#include <cstddef>
#include <cstdio>
#include <memory>
#include <string>

#include <vistask/vs/servo_loop.hpp>

namespace vistask::report {

class Progress {
 public:
  //! `total` steps (at least 1) of a run called `label`, shown on `out` (stderr by default, so
  //! that a program's results on stdout stay clean). On a terminal the bar is redrawn at each
  //! percent; otherwise a line is written at each `every_percent` (10 by default).
  Progress(std::string label, std::size_t total, std::FILE* out = stderr, int every_percent = 10);
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  //! Finishes the line if the run did not.
  ~Progress();

  //! `done` steps of the total are done (clamped to it); `note` is shown after the count.
  void update(std::size_t done, const std::string& note = {});
  //! One more step.
  void advance(const std::string& note = {}) { update(done_ + 1, note); }
  //! The run is over (possibly early): the bar is completed with `note` and its line ended.
  void finish(const std::string& note = "done");

  std::size_t done() const { return done_; }
  //! True when the output is a terminal (the bar), false for plain lines.
  bool terminal() const { return tty_; }

 private:
  void draw(const std::string& note);
  std::string label_;
  std::size_t total_, done_{0};
  std::FILE* out_;
  int every_, last_shown_{-1};
  bool tty_, finished_{false};
};

//! An observer of a servo loop that advances a Progress at each step.
class ProgressObserver final : public vs::Observer {
 public:
  explicit ProgressObserver(Progress& progress) : progress_(progress) {}
  void on_step(const vs::StepSummary&) override { progress_.advance(); }

 private:
  Progress& progress_;
};

}  // namespace vistask::report
