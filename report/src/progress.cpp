#include <vistask/report/progress.hpp>

#include <algorithm>

#include <unistd.h>

namespace vistask::report {

Progress::Progress(std::string label, std::size_t total, std::FILE* out, int every_percent)
    : label_(std::move(label)),
      total_(std::max<std::size_t>(total, 1)),
      out_(out),
      every_(std::clamp(every_percent, 1, 100)),
      tty_(out != nullptr && isatty(fileno(out)) == 1) {}

Progress::~Progress() {
  if (!finished_ && tty_ && last_shown_ >= 0) {
    std::fputc('\n', out_);
    std::fflush(out_);
  }
}

void Progress::update(std::size_t done, const std::string& note) {
  done_ = std::min(done, total_);
  if (!out_ || finished_) return;
  const int percent = static_cast<int>(100 * done_ / total_);
  if (tty_) {
    if (percent == last_shown_) return;
  } else {
    // A line at each multiple of every_ percent passed, none at 0 %.
    if (percent / every_ <= std::max(0, last_shown_) / every_) return;
  }
  last_shown_ = percent;
  draw(note);
}

void Progress::finish(const std::string& note) {
  if (finished_ || !out_) return;
  if (tty_) {
    draw(note);
    std::fputc('\n', out_);
  } else {
    std::fprintf(out_, "%s: %s after %zu of %zu steps\n", label_.c_str(), note.c_str(), done_,
                 total_);
  }
  std::fflush(out_);
  finished_ = true;
}

void Progress::draw(const std::string& note) {
  const int percent = static_cast<int>(100 * done_ / total_);
  if (tty_) {
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(kWidth * done_ / total_);
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.resize(kWidth, '.');
    std::fprintf(out_, "\r%s [%s] %3d %% (%zu/%zu)%s%s\033[K", label_.c_str(), bar.c_str(), percent,
                 done_, total_, note.empty() ? "" : " ", note.c_str());
  } else {
    std::fprintf(out_, "%s: %d %% (%zu of %zu)%s%s\n", label_.c_str(), percent, done_, total_,
                 note.empty() ? "" : " ", note.c_str());
  }
  std::fflush(out_);
}

}  // namespace vistask::report
