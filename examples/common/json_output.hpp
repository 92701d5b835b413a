// SPDX-License-Identifier: MIT
/// \file The examples' JSON files (summary.json, mohr.json) with nlohmann-json:
/// `ordered_json` keeps members in insertion order; numbers are written in a round-trip form
/// (a re-read double is bit-identical), NaN and infinities as null. write_json_atomic()
/// replaces the file through io/atomic_file.hpp, so a summary.json is never seen half-written.
#pragma once
#include <nlohmann/json.hpp>

#include <hfdem/io/atomic_file.hpp>

#include <string>

namespace example_json {

using json = nlohmann::ordered_json;

/// Pretty JSON text (2 spaces per level, a final newline) written to `path` atomically.
inline void write_json_atomic(const std::string& path, const json& v, hfdem::io::atomic_options opt = {}) {
  hfdem::io::write_file_atomic(path, v.dump(2) + "\n", opt);
}

/// Reads a JSON file (io_error if unreadable; nlohmann::json::parse_error, naming line and
/// column, if malformed).
inline json read_json_file(const std::string& path) { return json::parse(hfdem::io::read_file(path)); }

}  // namespace example_json
