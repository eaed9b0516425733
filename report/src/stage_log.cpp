#include <vistask/report/stage_log.hpp>

namespace vistask::report {

void StageLog::on_stage_start(std::size_t index, const vs::Stage& stage) {
  spans_.push_back({index, stage, steps_, steps_, std::nullopt});
}

void StageLog::on_stage_end(std::size_t, const vs::Stage&, const vs::StageResult& result) {
  if (spans_.empty()) return;
  spans_.back().end_step = steps_;
  spans_.back().result = result;
}

const StageLog::Span* StageLog::span_of(std::size_t step) const {
  for (const Span& s : spans_) {
    const std::size_t end = s.result ? s.end_step : steps_;
    if (step >= s.first_step && step < end) return &s;
  }
  return nullptr;
}

}  // namespace vistask::report
