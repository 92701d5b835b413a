// SPDX-License-Identifier: MIT
/// \file The folders of a sweep (docs/sweep.md "Folders"):
///
///     OUT/sweep.json            the table's rows, the base scenario, the hydraulic_fracture
///                               options and checkpoint cadence (a later `run` must agree)
///     OUT/runs/0007/            one folder per run, named by the index (4 digits or more)
///         scenario.toml         the run's scenario (run_scenario.hpp)
///         manifest.json         scenario, seed, provenance, attempts, status (atomic)
///         log.txt               hydraulic_fracture's stdout and stderr, every attempt appended
///         out/                  hydraulic_fracture --out (summary.json, checkpoint.hfdem, ...)
///         done                  written last, atomically (io/atomic_file.hpp): the run is over
///         .hfdem.lock           held (flock) by the process running it (output_folder.hpp)
///
/// A run is *finished* when `done` exists; its exit status is in `done` and in the manifest.
/// hydraulic_fracture's status 0 (done) and 3 (the simulation failed: deterministic for one
/// scenario and seed) finish a run; any other end (killed, 2, 4, 5) leaves it unfinished, and
/// the next attempt continues from out/checkpoint.hfdem when there is one.
#pragma once
#include <hfdem/io/atomic_file.hpp>
#include <hfdem/io/error.hpp>

#include <nlohmann/json.hpp>

#include "output_folder.hpp"
#include "run_table.hpp"

#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

namespace sweep {

using json = nlohmann::ordered_json;
namespace fs = std::filesystem;

/// "0007" for index 7 (4 digits, more when needed).
inline std::string run_name(std::uint64_t index) {
  char b[32];
  std::snprintf(b, sizeof b, "%04llu", (unsigned long long)index);
  return b;
}

struct run_paths {
  fs::path dir;
  run_paths() = default;
  explicit run_paths(const fs::path& sweep_dir, std::uint64_t index) : dir(sweep_dir / "runs" / run_name(index)) {}
  fs::path scenario() const { return dir / "scenario.toml"; }
  fs::path manifest() const { return dir / "manifest.json"; }
  fs::path log() const { return dir / "log.txt"; }
  fs::path out() const { return dir / "out"; }
  fs::path done() const { return dir / "done"; }
  fs::path summary() const { return out() / "summary.json"; }
  fs::path checkpoint() const { return out() / "checkpoint.hfdem"; }
  fs::path lock() const { return dir / example_output::output_folder::lock_name; }
};

inline std::optional<json> read_json_if(const fs::path& p) {
  std::error_code ec;
  if (!fs::exists(p, ec)) return std::nullopt;
  try {
    return json::parse(hfdem::io::read_file(p.string()));
  } catch (const json::parse_error&) {
    return std::nullopt;  // written atomically, so only a foreign file is unreadable
  }
}

inline void write_json(const fs::path& p, const json& j) { hfdem::io::write_file_atomic(p.string(), j.dump(2) + "\n"); }

/// The state of one run as `status` and `collect` see it.
enum class run_state { pending, running, interrupted, done, failed };

inline const char* state_name(run_state s) {
  switch (s) {
    case run_state::pending: return "pending";
    case run_state::running: return "running";
    case run_state::interrupted: return "interrupted";
    case run_state::done: return "done";
    case run_state::failed: return "failed";
  }
  return "?";
}

/// Is the run's lock held by a live process? A shared, non-blocking flock probe: it fails only
/// while a runner holds the exclusive lock (a lock file left by a killed runner is not held).
inline bool lock_held(const run_paths& r) {
  const int fd = ::open(r.lock().c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool held = ::flock(fd, LOCK_SH | LOCK_NB) != 0 && errno == EWOULDBLOCK;
  ::close(fd);
  return held;
}

/// The exit status recorded in `done` (the marker's JSON), or nullopt when there is no marker.
inline std::optional<int> done_status(const run_paths& r) {
  const auto d = read_json_if(r.done());
  if (!d || !d->contains("exit_status") || !(*d)["exit_status"].is_number_integer()) return std::nullopt;
  return (*d)["exit_status"].get<int>();
}

inline run_state state_of(const run_paths& r) {
  if (const auto s = done_status(r)) return *s == 0 ? run_state::done : run_state::failed;
  if (lock_held(r)) return run_state::running;
  std::error_code ec;
  return fs::exists(r.manifest(), ec) ? run_state::interrupted : run_state::pending;
}

/// The lock of one run: example_output::output_folder on the run folder (restart mode: nothing
/// in it is cleared). nullptr when another process holds it.
inline std::unique_ptr<example_output::output_folder> try_lock(const run_paths& r) {
  std::error_code ec;
  fs::create_directories(r.dir, ec);
  if (ec) hfdem::io::detail::throw_io("create the run folder", r.dir.string(), ec.value());
  // a `status` probe (a shared lock for a moment) can make the exclusive lock fail: try again
  for (int attempt = 0;; ++attempt) {
    try {
      return std::make_unique<example_output::output_folder>(r.dir.string(), "sweep",
                                                             example_output::folder_options{.restart = true});
    } catch (const hfdem::io::io_error&) {
      if (attempt >= 4) {
        if (lock_held(r)) return nullptr;  // another runner has it
        throw;
      }
      ::usleep(50000);
    }
  }
}

}  // namespace sweep
