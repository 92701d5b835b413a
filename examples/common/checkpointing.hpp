// SPDX-License-Identifier: MIT
/// \file Checkpoint / restart plumbing shared by the examples (issue 3 item 5, docs/outputs.md):
/// the `--checkpoint-every N|Ts` value (N steps or T simulated seconds), the schedule that
/// says when the next checkpoint is due (recomputed from the clock after a restart), the
/// refusal of a checkpoint written by another example or with other options, CSV time series
/// that a restart cuts back to their length at the checkpoint (the output cursor) and continues
/// (a VTK series resumes through io::vtk_series::resume_point). The checkpoint itself is written with io/checkpoint.hpp or
/// io/coupled_checkpoint.hpp (atomically, the previous file kept as `.prev`).
#pragma once
#include <hfdem/io/binary_archive.hpp>
#include <hfdem/io/csv.hpp>
#include <hfdem/io/option_diff.hpp>
#include <hfdem/io/simulation_output.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace example_checkpoint {

/// The value of `--checkpoint-every`: every `steps` steps, or every `seconds` simulated seconds.
struct every {
  std::uint64_t steps = 0;  ///< N > 0: every N steps (0: not by steps)
  double seconds = 0;       ///< T > 0: each time the clock passes a multiple of T [s]
  bool on() const { return steps > 0 || seconds > 0; }
};

/// Parses "N" (a whole number of steps, 0 < N <= 2^53) or "Ts" (simulated seconds, finite, > 0);
/// std::invalid_argument with the accepted forms otherwise.
inline every parse_every(const std::string& v) {
  char* end = nullptr;
  const double x = std::strtod(v.c_str(), &end);
  const bool seconds = end != v.c_str() && std::string(end) == "s";
  // finite, and a step count that a 64-bit counter holds exactly (<= 2^53)
  if (!(x > 0) || !std::isfinite(x) || end == v.c_str() ||
      (!seconds && (*end != '\0' || x != std::floor(x) || x > 9007199254740992.0)))
    throw std::invalid_argument("--checkpoint-every needs N (steps, > 0) or Ts (simulated seconds, > 0), not '" + v + "'");
  every e;
  if (seconds) e.seconds = x;
  else e.steps = std::uint64_t(x);
  return e;
}

/// When a run writes its next checkpoint: every N steps, or each time the clock passes a
/// multiple of T seconds (recomputed from the clock after a restart).
struct checkpoint_schedule {
  every e;
  double next_t = 0;
  explicit checkpoint_schedule(every ev) : e(ev) {}
  /// Continue after a restart at time t.
  void resume(double t) {
    if (e.seconds > 0) next_t = (std::floor(t / e.seconds) + 1) * e.seconds;
  }
  /// After step number `steps` (counted from the start of the run) reaching time t: is a
  /// checkpoint due?
  bool due(std::uint64_t steps, double t) {
    if (e.steps > 0) return steps % e.steps == 0;
    if (e.seconds > 0 && t >= next_t) {
      resume(t);
      return true;
    }
    return false;
  }
};

/// Refuses a checkpoint of another example, or one written with other options: `run.example`
/// and `run.options` (a text of every option that changes the results) must match; the
/// refusal names each option that differs (io::describe_option_differences).
inline void check_run(const hfdem::io::archive_reader& r, const std::string& example, const std::string& options) {
  const std::string e = r.get_string("run.example"), o = r.get_string("run.options");
  if (e != example)
    throw hfdem::io::checkpoint_error("hfdem: checkpoint '" + r.path() + "' refused: written by " + e + ", this is " + example);
  if (o != options)
    throw hfdem::io::checkpoint_error("hfdem: checkpoint '" + r.path() + "' refused: written with other options (" +
                                      hfdem::io::describe_option_differences(o, options) +
                                      "); restart with the same options");
}
inline void put_run(hfdem::io::archive_writer& w, const std::string& example, const std::string& options) {
  w.put_string("run.example", example);
  w.put_string("run.options", options);
}

/// A CSV time series that survives restarts: a fresh run starts the file; a restart cuts it
/// back to the `bytes` it had at the checkpoint and appends. csv_bytes() flushes first.
inline std::unique_ptr<hfdem::io::csv_writer> series_csv(const std::string& path, std::vector<std::string> cols,
                                                         bool restart, std::uint64_t bytes) {
  hfdem::io::csv_options co;
  if (restart) {
    if (!std::filesystem::exists(path) || std::filesystem::file_size(path) < bytes)
      throw hfdem::io::checkpoint_error("hfdem: cannot restart: '" + path + "' is missing or shorter than at the checkpoint");
    std::filesystem::resize_file(path, bytes);
    co.append = true;
  }
  return std::make_unique<hfdem::io::csv_writer>(path, std::move(cols), co);
}
inline std::uint64_t csv_bytes(hfdem::io::csv_writer& w) {
  w.flush();
  return std::uint64_t(std::filesystem::file_size(w.path()));
}

}  // namespace example_checkpoint
