// SPDX-License-Identifier: MIT
/// \file What a run's manifest.json records about where and with what it ran: the library
/// version (hfdem/version.hpp), the compiler of this build, the host, the git commit of the
/// source tree the examples were built from (HFDEM_SOURCE_DIR; asked of git when the sweep
/// starts, with "dirty" when that tree has uncommitted changes; null when there is no git or no
/// tree, e.g. an installed copy), the Slurm job and array task, and UTC time stamps. POSIX.
#pragma once
#include <hfdem/version.hpp>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <optional>
#include <string>

#include <unistd.h>

namespace sweep {

/// "2026-12-18T19:37:26.123Z" of a system-clock time point.
inline std::string utc_text(std::chrono::system_clock::time_point t) {
  const std::time_t s = std::chrono::system_clock::to_time_t(t);
  std::tm tm{};
  ::gmtime_r(&s, &tm);
  char buf[40];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(t.time_since_epoch()).count() % 1000;
  char out[48];
  std::snprintf(out, sizeof out, "%s.%03dZ", buf, int(ms));
  return out;
}

inline std::string host_name() {
  char h[256] = {};
  if (::gethostname(h, sizeof h - 1) != 0) return "unknown";
  return h;
}

inline std::string compiler_text() {
#if defined(__clang__)
  return std::string("clang ") + __clang_version__;
#elif defined(__GNUC__)
  return std::string("g++ ") + __VERSION__;
#else
  return "unknown";
#endif
}

/// The first line git prints for `args` in the source tree, or nullopt.
inline std::optional<std::string> git_line([[maybe_unused]] const std::string& args) {
#ifdef HFDEM_SOURCE_DIR
  const std::string cmd = "git -C '" HFDEM_SOURCE_DIR "' " + args + " 2>/dev/null";
  std::FILE* p = ::popen(cmd.c_str(), "r");
  if (p == nullptr) return std::nullopt;
  char buf[256] = {};
  const bool got = std::fgets(buf, sizeof buf, p) != nullptr;
  const int rc = ::pclose(p);
  if (rc != 0) return std::nullopt;
  std::string s = got ? buf : "";
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
  return s;
#else
  return std::nullopt;
#endif
}

/// {git_commit, git_dirty, library_version, compiler}: the same for every run of one sweep process.
inline nlohmann::ordered_json build_provenance() {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  const auto commit = git_line("rev-parse HEAD");
  j["git_commit"] = commit ? nlohmann::ordered_json(*commit) : nlohmann::ordered_json();
  if (commit) {
    const auto dirty = git_line("status --porcelain --untracked-files=no");
    j["git_dirty"] = dirty.has_value() && !dirty->empty();
  } else {
    j["git_dirty"] = nullptr;
  }
#ifdef HFDEM_SOURCE_DIR
  j["source_dir"] = HFDEM_SOURCE_DIR;
#endif
  j["library_version"] = HFDEM_VERSION_STRING;
  j["compiler"] = compiler_text();
  return j;
}

/// {job_id, array_job_id, array_task_id} from the Slurm environment, or null outside Slurm.
inline nlohmann::ordered_json slurm_info() {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (const char* k : {"SLURM_JOB_ID", "SLURM_ARRAY_JOB_ID", "SLURM_ARRAY_TASK_ID"})
    if (const char* v = std::getenv(k); v && *v) j[k] = v;
  return j.empty() ? nlohmann::ordered_json() : j;
}

}  // namespace sweep
