#include "hfgrid/core/progress.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace hfgrid {

std::string format_duration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  const long t = std::lround(s);
  char buf[32];
  if (t >= 3600)
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", t / 3600, (t / 60) % 60);
  else if (t >= 60)
    std::snprintf(buf, sizeof buf, "%ldm%02lds", t / 60, t % 60);
  else
    std::snprintf(buf, sizeof buf, "%lds", t);
  return buf;
}

ProgressLine::ProgressLine(std::string label, std::size_t total, std::function<void(const std::string&)> sink)
    : label_(std::move(label)), total_(total), sink_(std::move(sink)), start_(SteadyClock::now()) {}

void ProgressLine::update(std::size_t done) {
  update(done, total_ > 0 ? static_cast<double>(done) / static_cast<double>(total_) : 1.0);
}

void ProgressLine::update(std::size_t done, double fraction, const std::string& detail) {
  draw(std::to_string(done) + "/" + std::to_string(total_), fraction, done >= total_, detail);
}

void ProgressLine::update_fraction(double fraction, bool last, const std::string& detail) {
  char pct[16];
  std::snprintf(pct, sizeof pct, "%3.0f%%", 100.0 * std::clamp(fraction, 0.0, 1.0));
  draw(pct, fraction, last, detail);
}

void ProgressLine::draw(const std::string& count, double fraction, bool last, const std::string& detail) {
  if (!sink_) return;
  const auto now = SteadyClock::now();
  if (!last && drawn_ && std::chrono::duration<double>(now - last_).count() < min_interval_s) return;
  last_ = now;
  drawn_ = true;
  const double elapsed_s = std::chrono::duration<double>(now - start_).count();
  const double f = std::clamp(fraction, 0.0, 1.0);
  // The time left at the rate so far (work fraction per second); unknown before any work is done.
  const double eta_s = f > 0.0 ? elapsed_s * (1.0 - f) / f : NAN;
  constexpr int kWidth = 30;
  const int fill = static_cast<int>(std::lround(f * kWidth));
  std::string line = "\r" + label_ + (label_.empty() ? "[" : " [") +
                     std::string(static_cast<std::size_t>(fill), '#') +
                     std::string(static_cast<std::size_t>(kWidth - fill), ' ') + "] " + count + " elapsed " +
                     format_duration(elapsed_s) + " ETA " + format_duration(last ? 0.0 : eta_s) +
                     (detail.empty() ? "" : ", " + detail) + "   ";
  if (last) line += "\n";
  sink_(line);
}

}  // namespace hfgrid
