// SPDX-License-Identifier: MIT
/// \file Progress of a long run on stderr: step, simulated time, fraction done, rate
/// (steps per wall second), elapsed wall time and estimated time left. On a terminal it is a
/// single line redrawn in place (carriage return); otherwise (log file, CI) a plain line every
/// `interval_s` seconds. `quiet` silences it (the examples' --quiet). The clock is injectable
/// so the arithmetic is tested with a fake clock. ETA = elapsed * (1 - f) / f, f the fraction
/// of `total` done (steps, or simulated seconds), i.e. the mean rate since start.
#pragma once
#include <hfdem/core/error.hpp>
#include <hfdem/io/clock.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>
#include <string_view>

#include <unistd.h>

namespace hfdem::io {

/// What progress_params::total counts.
enum class progress_unit { steps, simulated_seconds };

struct progress_params {
  /// Work of the whole run: number of steps, or simulated time [s] (see unit); > 0.
  double total = 1.0;
  progress_unit unit = progress_unit::steps;
  /// Print nothing at all.
  bool quiet = false;
  /// Wall time between plain lines when not on a terminal [s].
  double interval_s = 10.0;
  /// Wall time between redraws on a terminal [s].
  double redraw_s = 0.2;
  /// Output stream (default stderr).
  std::FILE* stream = nullptr;
  /// Force terminal (true) or plain-line (false) mode; default: isatty(stream).
  std::optional<bool> terminal = std::nullopt;
  /// Prefix of every line, e.g. the example's name.
  std::string label = {};
  /// Wall clock (default: steady clock).
  wall_clock clock = {};

  void validate() const {
    require_positive("total", total);
    require_positive("interval_s", interval_s);
    require_non_negative("redraw_s", redraw_s);
  }
};

/// The numbers a progress line shows.
struct progress_estimate {
  double fraction = 0.0;   ///< of total, in [0, 1]
  double elapsed_s = 0.0;  ///< wall time since construction [s]
  double rate = 0.0;       ///< steps per wall second [1/s] since construction
  double eta_s = std::numeric_limits<double>::quiet_NaN();  ///< wall time left [s]; NaN while unknown
};

/// "1:02:03", or "--:--" for an unknown duration.
inline std::string format_duration(double s) {
  if (!std::isfinite(s) || s < 0) return "--:--";
  const auto total = static_cast<std::int64_t>(std::llround(s));
  const auto h = total / 3600, m = (total / 60) % 60, sec = total % 60;
  char buf[48];
  if (h > 0) std::snprintf(buf, sizeof buf, "%lld:%02lld:%02lld", (long long)h, (long long)m, (long long)sec);
  else std::snprintf(buf, sizeof buf, "%lld:%02lld", (long long)m, (long long)sec);
  return buf;
}

class progress_reporter {
 public:
  explicit progress_reporter(progress_params p) : p_(std::move(p)) {
    p_.validate();
    if (!p_.stream) p_.stream = stderr;
    if (!p_.clock) p_.clock = default_clock();
    terminal_ = p_.terminal ? *p_.terminal : ::isatty(::fileno(p_.stream)) == 1;
    start_ = p_.clock();
    last_print_ = start_;
  }

  /// The estimate for a run at `step` and simulated time `sim_time` [s], without printing.
  progress_estimate estimate(std::uint64_t step, double sim_time) const {
    progress_estimate e;
    e.elapsed_s = p_.clock() - start_;
    const double done = p_.unit == progress_unit::steps ? double(step) : sim_time;
    e.fraction = std::clamp(done / p_.total, 0.0, 1.0);
    if (e.elapsed_s > 0) e.rate = double(step - first_step_) / e.elapsed_s;
    if (e.fraction >= 1.0) e.eta_s = 0.0;
    else if (e.fraction > first_fraction_ && e.elapsed_s > 0)
      e.eta_s = e.elapsed_s * (1.0 - e.fraction) / (e.fraction - first_fraction_);
    return e;
  }

  /// The progress line for the given state (no carriage return or newline).
  std::string format(std::uint64_t step, double sim_time) const {
    const progress_estimate e = estimate(step, sim_time);
    char buf[256];
    std::snprintf(buf, sizeof buf, "%s%sstep %llu  t = %.4g s  %5.1f %%  %.3g steps/s  elapsed %s  left %s",
                  p_.label.c_str(), p_.label.empty() ? "" : ": ", (unsigned long long)step, sim_time,
                  100.0 * e.fraction, e.rate, format_duration(e.elapsed_s).c_str(),
                  format_duration(e.eta_s).c_str());
    return buf;
  }

  /// Call every step (cheap: reads the clock, prints only when an interval has passed).
  void update(std::uint64_t step, double sim_time) {
    if (!started_) {  // rate and ETA count from the first update (a restart starts mid-run)
      started_ = true;
      first_step_ = step;
      const double done = p_.unit == progress_unit::steps ? double(step) : sim_time;
      first_fraction_ = std::clamp(done / p_.total, 0.0, 1.0);
      if (first_fraction_ >= 1.0) first_fraction_ = 0.0;
    }
    last_step_ = step;
    last_time_ = sim_time;
    if (p_.quiet) return;
    const double now = p_.clock();
    if (now - last_print_ < (terminal_ ? p_.redraw_s : p_.interval_s)) return;
    last_print_ = now;
    print(format(step, sim_time), false);
  }

  /// Prints the final state (terminal: ends the line). Idempotent.
  void finish() {
    if (finished_ || p_.quiet) { finished_ = true; return; }
    finished_ = true;
    print(format(last_step_, last_time_), true);
  }

  bool terminal() const noexcept { return terminal_; }

 private:
  void print(const std::string& line, bool final) {
    if (terminal_) {
      std::string out = "\r" + line;
      if (line.size() < width_) out.append(width_ - line.size(), ' ');  // erase a longer old line
      width_ = line.size();
      if (final) out += '\n';
      std::fputs(out.c_str(), p_.stream);
    } else {
      std::fputs((line + "\n").c_str(), p_.stream);
    }
    std::fflush(p_.stream);
  }

  progress_params p_;
  bool terminal_ = false, started_ = false, finished_ = false;
  double start_ = 0.0, last_print_ = 0.0, first_fraction_ = 0.0;
  std::uint64_t first_step_ = 0, last_step_ = 0;
  double last_time_ = 0.0;
  std::size_t width_ = 0;
};

/// True if the command line holds --quiet or -q (the examples' switch for progress_params::quiet).
inline bool quiet_requested(int argc, const char* const* argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    if (a == "--quiet" || a == "-q") return true;
  }
  return false;
}

}  // namespace hfdem::io
