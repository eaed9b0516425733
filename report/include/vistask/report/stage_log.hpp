#pragma once
//! \file stage_log.hpp
//! The stages a servo loop ran, with the steps each spanned: what a report needs to label a
//! trace's error rows and to mark the stage changes on a plot. An observer of the loop, added
//! before its first step, so that its step count is the trace's row index.

#include <cstddef>
#include <optional>
#include <vector>

#include <vistask/vs/servo_loop.hpp>

namespace vistask::report {

class StageLog final : public vs::Observer {
 public:
  //! One stage run: its steps are [first_step, end_step) of the loop's trace.
  struct Span {
    //! The stage's index in its sequence (0 for a lone stage).
    std::size_t index{0};
    vs::Stage stage;
    std::size_t first_step{0}, end_step{0};
    //! The result, once the stage has ended.
    std::optional<vs::StageResult> result;
  };

  void on_step(const vs::StepSummary&) override { ++steps_; }
  void on_stage_start(std::size_t index, const vs::Stage& stage) override;
  void on_stage_end(std::size_t index, const vs::Stage& stage,
                    const vs::StageResult& result) override;

  //! The stages in the order they started.
  const std::vector<Span>& spans() const { return spans_; }
  //! Steps seen.
  std::size_t steps() const { return steps_; }
  //! The span that holds a step, or null (a step outside any stage).
  const Span* span_of(std::size_t step) const;

 private:
  std::vector<Span> spans_;
  std::size_t steps_{0};
};

}  // namespace vistask::report
