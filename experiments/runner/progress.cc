#include "experiments/runner/progress.h"

#include <chrono>
#include <cmath>
#include <cstdio>

#include "base/format_number.h"

namespace ltldmp::experiments::runner {
namespace {

// Redrawing more often only costs terminal time; a person cannot read faster.
constexpr double kRedrawInterval = 0.1;

double SteadySeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Cuts `line` to `width` bytes without splitting a UTF-8 character (a wrapped line could not
// be redrawn with '\r').
std::string Fit(const std::string& line, int width) {
  if (width <= 0 || static_cast<int>(line.size()) < width) return line;
  size_t cut = static_cast<size_t>(width - 1);
  while (cut > 0 && (static_cast<unsigned char>(line[cut]) & 0xC0) == 0x80) --cut;
  return line.substr(0, cut);
}

std::string OneLine(const std::string& text) {
  std::string line = text;
  for (char& c : line) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return line;
}

}  // namespace

ProgressReporter::ProgressReporter(std::ostream& err, Options options, int total, int already_done)
    : err_(err),
      options_(std::move(options)),
      total_(total),
      start_(options_.now ? options_.now() : SteadySeconds()),
      done_(already_done) {
  if (!options_.now) options_.now = SteadySeconds;
}

std::string ProgressReporter::FormatDuration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) seconds = 0;
  const long total = std::lround(seconds);
  char buffer[32];
  if (total >= 3600) {
    std::snprintf(buffer, sizeof(buffer), "%ld:%02ld:%02ld", total / 3600, total / 60 % 60,
                  total % 60);
  } else {
    std::snprintf(buffer, sizeof(buffer), "%02ld:%02ld", total / 60, total % 60);
  }
  return buffer;
}

std::string ProgressReporter::StatusLineLocked() const {
  std::string line = "[" + std::to_string(done_) + "/" + std::to_string(total_) + "] " +
                     std::to_string(running_.size()) + " running, eta ";
  if (finished_here_ == 0) {
    line += "--:--";
  } else {
    // Wall time per finished run so far, which already accounts for the parallel jobs.
    const double per_run = (options_.now() - start_) / finished_here_;
    line += FormatDuration(per_run * (total_ - done_));
  }
  if (!running_.empty()) {
    const Active& oldest = running_.begin()->second;
    line += "  " + oldest.id;
    if (!oldest.text.empty()) {
      line += " (" + OneLine(oldest.text) + ")";
    } else if (oldest.fraction > 0) {
      line += " (" + std::to_string(std::lround(100 * oldest.fraction)) + "%)";
    }
  }
  return line;
}

void ProgressReporter::DrawLocked(bool force) {
  if (!options_.terminal) return;
  const double now = options_.now();
  if (!force && now - last_draw_ < kRedrawInterval) return;
  last_draw_ = now;
  // "\033[K" clears what a longer previous line left to the right.
  err_ << "\r" << Fit(StatusLineLocked(), options_.width) << "\033[K" << std::flush;
  line_shown_ = true;
}

void ProgressReporter::Started(int index, const std::string& id) {
  std::lock_guard<std::mutex> lock(mutex_);
  running_[index] = Active{id, 0, ""};
  DrawLocked(false);
}

void ProgressReporter::Progress(int index, double fraction, const std::string& text) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = running_.find(index);
  if (it == running_.end()) return;
  it->second.fraction = fraction;
  it->second.text = text;
  DrawLocked(false);
}

void ProgressReporter::Finished(int index, const std::string& id, RunStatus status,
                                const std::string& failure, double seconds) {
  std::lock_guard<std::mutex> lock(mutex_);
  running_.erase(index);
  ++done_;
  ++finished_here_;
  const std::string time = base::FormatFixed(seconds, 1) + " s";
  const std::string counter = "[" + std::to_string(done_) + "/" + std::to_string(total_) + "]";
  if (!options_.terminal) {
    err_ << counter << " " << RunStatusName(status) << " " << time << "  " << id;
    if (status == RunStatus::kFailed) err_ << ": " << OneLine(failure);
    err_ << "\n" << std::flush;
    return;
  }
  if (status == RunStatus::kFailed) {
    // A failure stays on screen above the status line instead of being redrawn away.
    err_ << "\r\033[K" << counter << " failed " << time << "  " << id << ": " << OneLine(failure)
         << "\n";
    DrawLocked(true);
    return;
  }
  DrawLocked(false);
}

void ProgressReporter::Close() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (options_.terminal && line_shown_) err_ << "\r\033[K" << std::flush;
  line_shown_ = false;
}

}  // namespace ltldmp::experiments::runner
