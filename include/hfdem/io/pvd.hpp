// SPDX-License-Identifier: MIT
/// \file ParaView collection (.pvd) of a time series: `pvd_writer::add(time, file)` appends a
/// (timestep, file) entry and rewrites the whole collection atomically, so the .pvd on disk is
/// always a complete, valid file listing every .vtp written so far: open it in ParaView and
/// the whole run plays with its simulated times. File names are stored relative to the .pvd's
/// directory, so an output folder can be moved. A restarted run can resume a collection,
/// dropping entries later than the restart time.
#pragma once
#include <hfdem/core/error.hpp>
#include <hfdem/io/atomic_file.hpp>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace hfdem::io {

/// How a pvd_writer starts.
struct pvd_options {
  /// Continue the entries of an existing .pvd (restart) instead of starting empty.
  bool resume = false;
  /// With resume: keep only entries with timestep <= this [s] (the restart time).
  double keep_until_s = std::numeric_limits<double>::infinity();

  void validate() const {
    if (std::isnan(keep_until_s)) throw_invalid("keep_until_s", keep_until_s, "[-inf, inf]");
  }
};

/// One entry of a collection.
struct pvd_entry {
  double time = 0.0;  ///< simulated time [s]
  int part = 0;       ///< part index (several files per time step, e.g. particles and bonds)
  std::string file;   ///< relative to the .pvd's directory
};

class pvd_writer {
 public:
  /// Creates (or, with resume, re-reads) the collection and writes it at once.
  explicit pvd_writer(std::string path, pvd_options opt = {}) : path_(std::move(path)) {
    opt.validate();
    std::error_code ec;
    if (opt.resume && std::filesystem::exists(path_, ec)) {
      for (auto& e : parse(read_file(path_)))
        if (e.time <= opt.keep_until_s) entries_.push_back(std::move(e));
    }
    rewrite();
  }

  /// \brief Adds `file` at simulated time `time` [s] and rewrites the collection atomically.
  /// \param file the path the .vtp was written to (relative to the current directory, or
  ///        absolute); stored relative to the .pvd's directory.
  void add(double time, const std::string& file, int part = 0) {
    require_finite("time", time);
    require_at_least("part", part, 0);
    if (file.empty()) throw invalid_parameter("hfdem: parameter 'file' of a .pvd entry is empty");
    namespace fs = std::filesystem;
    const fs::path base = fs::absolute(fs::path(path_)).lexically_normal().parent_path();
    const fs::path rel = fs::absolute(fs::path(file)).lexically_normal().lexically_relative(base);
    entries_.push_back({time, part, rel.empty() ? file : rel.generic_string()});
    rewrite();
  }

  const std::vector<pvd_entry>& entries() const noexcept { return entries_; }
  const std::string& path() const noexcept { return path_; }

  /// The collection as XML text.
  std::string to_string() const {
    std::string x = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <Collection>\n";
    char buf[32];
    for (const auto& e : entries_) {
      const auto r = std::to_chars(buf, buf + sizeof buf, e.time);
      x += "    <DataSet timestep=\"" + std::string(buf, r.ptr) + "\" group=\"\" part=\"" + std::to_string(e.part) +
           "\" file=\"" + escape(e.file) + "\"/>\n";
    }
    x += "  </Collection>\n</VTKFile>\n";
    return x;
  }

 private:
  void rewrite() const { write_file_atomic(path_, to_string(), atomic_options{.fsync = false}); }

  static std::string escape(std::string_view s) {
    std::string o;
    for (char c : s) {
      if (c == '&') o += "&amp;";
      else if (c == '"') o += "&quot;";
      else if (c == '<') o += "&lt;";
      else if (c == '>') o += "&gt;";
      else o += c;
    }
    return o;
  }
  static std::string unescape(std::string_view s) {
    std::string o;
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (s[i] != '&') { o += s[i]; continue; }
      const auto semi = s.find(';', i);
      const auto ent = s.substr(i, semi - i + 1);
      if (ent == "&amp;") o += '&';
      else if (ent == "&quot;") o += '"';
      else if (ent == "&lt;") o += '<';
      else if (ent == "&gt;") o += '>';
      else if (ent == "&apos;") o += '\'';
      else o += ent;
      i = semi;
    }
    return o;
  }
  /// Reads the DataSet entries of a collection written by this class.
  std::vector<pvd_entry> parse(const std::string& text) const {
    std::vector<pvd_entry> out;
    std::size_t pos = 0;
    while ((pos = text.find("<DataSet", pos)) != std::string::npos) {
      const std::size_t end = text.find('>', pos);
      if (end == std::string::npos) break;
      const std::string_view tag(text.data() + pos, end - pos);
      auto attr = [&](std::string_view name) -> std::string {
        const std::string key = " " + std::string(name) + "=\"";
        const auto a = tag.find(key);
        if (a == std::string_view::npos) return {};
        const auto b = tag.find('"', a + key.size());
        return unescape(tag.substr(a + key.size(), b - a - key.size()));
      };
      pvd_entry e;
      const std::string ts = attr("timestep");
      const auto r = std::from_chars(ts.data(), ts.data() + ts.size(), e.time);
      if (r.ec != std::errc())
        throw invalid_parameter("hfdem: collection '" + path_ + "' has a DataSet without a valid timestep");
      const std::string part = attr("part");
      if (!part.empty()) std::from_chars(part.data(), part.data() + part.size(), e.part);
      e.file = attr("file");
      out.push_back(std::move(e));
      pos = end;
    }
    return out;
  }

  std::string path_;
  std::vector<pvd_entry> entries_;
};

}  // namespace hfdem::io
