// SPDX-License-Identifier: MIT
/// \file CSV time series: `csv_writer` appends one row per output interval to a file whose
/// first line names the columns (units in the names are the caller's job, e.g.
/// `time_s,wellbore_pressure_MPa`). Numbers are written in shortest round-trip form
/// (std::to_chars), so `read_csv()` gives back bit-identical doubles. The writer flushes
/// every `flush_every_rows` rows or `flush_every_seconds` of wall time, whichever comes
/// first, so a crash loses at most the last interval. `read_csv()` reads such a file back
/// (header + columns) for tests, restarts and post-processing.
#pragma once
#include <hfdem/core/error.hpp>
#include <hfdem/io/atomic_file.hpp>
#include <hfdem/io/clock.hpp>
#include <hfdem/io/error.hpp>

#include <charconv>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace hfdem::io {

/// How a csv_writer flushes and opens its file.
struct csv_options {
  /// Flush after this many rows [rows]; 0 disables the row criterion.
  std::size_t flush_every_rows = 64;
  /// Flush when this much wall time [s] has passed since the last flush (checked at each
  /// row); 0 flushes every row.
  double flush_every_seconds = 1.0;
  /// Continue an existing file (restart): its header must equal the columns; a partial last
  /// line left by a crash is cut off. A missing file is created as usual.
  bool append = false;
  /// Wall clock for the time criterion (default: steady clock).
  wall_clock clock = {};

  void validate() const { require_non_negative("flush_every_seconds", flush_every_seconds); }
};

namespace detail {
inline void append_csv_number(std::string& out, double x) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);  // shortest round trip; nan, inf, -inf
  out.append(buf, r.ptr);
}
template <class T>
inline void append_csv_value(std::string& out, T x) {
  if constexpr (std::is_floating_point_v<T>) {
    append_csv_number(out, static_cast<double>(x));
  } else if constexpr (std::is_same_v<T, bool>) {
    out += x ? '1' : '0';
  } else {
    char buf[24];
    const auto r = std::to_chars(buf, buf + sizeof buf, x);
    out.append(buf, r.ptr);
  }
}
inline std::string join_columns(const std::vector<std::string>& cols) {
  std::string h;
  for (std::size_t i = 0; i < cols.size(); ++i) {
    if (i > 0) h += ',';
    h += cols[i];
  }
  return h;
}
inline void validate_columns(const std::vector<std::string>& cols) {
  if (cols.empty()) throw invalid_parameter("hfdem: parameter 'columns' is empty; a CSV file needs at least one column");
  for (std::size_t i = 0; i < cols.size(); ++i) {
    const std::string& c = cols[i];
    if (c.empty())
      throw invalid_parameter("hfdem: parameter 'columns' has an empty name at position " + std::to_string(i));
    if (c.find_first_of(",\"\r\n") != std::string::npos)
      throw invalid_parameter("hfdem: parameter 'columns' name '" + c +
                              "' contains a comma, quote or line break");
    for (std::size_t j = 0; j < i; ++j)
      if (cols[j] == c) throw invalid_parameter("hfdem: parameter 'columns' repeats the name '" + c + "'");
  }
}
struct file_closer {
  void operator()(std::FILE* f) const noexcept { if (f) std::fclose(f); }
};
}  // namespace detail

/// \brief Incremental CSV writer: header at construction, one row per call, bounded loss.
/// Move-only; the destructor flushes and closes (errors there are swallowed: call close()
/// to see them).
class csv_writer {
 public:
  csv_writer(std::string path, std::vector<std::string> columns, csv_options opt = {})
      : path_(std::move(path)), columns_(std::move(columns)), opt_(std::move(opt)) {
    opt_.validate();
    detail::validate_columns(columns_);
    if (!opt_.clock) opt_.clock = default_clock();
    const std::string header = detail::join_columns(columns_);
    bool write_header = true;
    std::error_code ec;
    if (opt_.append && std::filesystem::exists(path_, ec) && std::filesystem::file_size(path_, ec) > 0) {
      const std::string old = read_file(path_);
      const std::size_t eol = old.find('\n');
      std::string first = old.substr(0, eol);
      if (!first.empty() && first.back() == '\r') first.pop_back();
      if (first != header)
        throw io_error("hfdem: cannot append to '" + path_ + "': its header '" + first +
                       "' differs from the columns '" + header + "'");
      const std::size_t last_nl = old.rfind('\n');
      if (last_nl + 1 != old.size())  // partial row from a crash: cut it off
        std::filesystem::resize_file(path_, last_nl + 1);
      write_header = false;
    }
    file_.reset(std::fopen(path_.c_str(), opt_.append ? "ab" : "wb"));
    if (!file_) detail::throw_io("open CSV file", path_);
    buffer_ = std::make_unique<char[]>(buffer_size);
    std::setvbuf(file_.get(), buffer_.get(), _IOFBF, buffer_size);  // we decide when to flush
    if (write_header) {
      put(header + "\n");
    }
    flush();
  }

  csv_writer(csv_writer&&) noexcept = default;
  csv_writer& operator=(csv_writer&&) = delete;  // would free the old buffer before its FILE
  ~csv_writer() {
    if (file_) std::fflush(file_.get());
  }

  const std::string& path() const noexcept { return path_; }
  const std::vector<std::string>& columns() const noexcept { return columns_; }
  /// Rows written by this writer (not counting rows of an appended-to file).
  std::size_t rows_written() const noexcept { return rows_; }

  /// One row of doubles; invalid_parameter if the count differs from the columns.
  void row(std::span<const double> values) {
    check_count(values.size());
    line_.clear();
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (i > 0) line_ += ',';
      detail::append_csv_number(line_, values[i]);
    }
    end_row();
  }

  /// One row of numbers of any arithmetic types (integers are written as integers).
  template <class... T>
    requires(sizeof...(T) > 0 && (std::is_arithmetic_v<T> && ...))
  void row(T... values) {
    check_count(sizeof...(T));
    line_.clear();
    bool first = true;
    ((line_ += (first ? "" : ","), first = false, detail::append_csv_value(line_, values)), ...);
    end_row();
  }

  /// Pushes buffered rows to the operating system (survives a crash of this process).
  void flush() {
    if (!file_) return;
    if (std::fflush(file_.get()) != 0) detail::throw_io("flush CSV file", path_);
    rows_since_flush_ = 0;
    last_flush_ = opt_.clock();
  }

  /// Flushes and closes; further rows throw.
  void close() {
    if (!file_) return;
    flush();
    if (std::fclose(file_.release()) != 0) detail::throw_io("close CSV file", path_);
  }

 private:
  static constexpr std::size_t buffer_size = std::size_t(1) << 16;

  void check_count(std::size_t n) const {
    if (n != columns_.size())
      throw invalid_parameter("hfdem: parameter 'row' has " + std::to_string(n) + " values for the " +
                              std::to_string(columns_.size()) + " columns of '" + path_ + "'");
    if (!file_) throw io_error("hfdem: CSV file '" + path_ + "' is closed");
  }
  void put(const std::string& s) {
    if (std::fwrite(s.data(), 1, s.size(), file_.get()) != s.size()) detail::throw_io("write CSV file", path_);
  }
  void end_row() {
    line_ += '\n';
    put(line_);
    ++rows_;
    ++rows_since_flush_;
    const bool by_rows = opt_.flush_every_rows > 0 && rows_since_flush_ >= opt_.flush_every_rows;
    if (by_rows || opt_.clock() - last_flush_ >= opt_.flush_every_seconds) flush();
  }

  std::string path_;
  std::vector<std::string> columns_;
  csv_options opt_;
  std::unique_ptr<char[]> buffer_;  // declared before file_: destroyed after the FILE is closed
  std::unique_ptr<std::FILE, detail::file_closer> file_;
  std::string line_;
  std::size_t rows_ = 0, rows_since_flush_ = 0;
  double last_flush_ = 0.0;
};

/// A CSV file read back: the header names and one vector of doubles per column.
struct csv_table {
  std::vector<std::string> header;
  std::vector<std::vector<double>> columns;

  std::size_t rows() const noexcept { return columns.empty() ? 0 : columns.front().size(); }
  /// The column called `name`; invalid_parameter listing the header if it is missing.
  const std::vector<double>& column(std::string_view name) const {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return columns[i];
    throw invalid_parameter("hfdem: CSV has no column '" + std::string(name) + "' (columns: " +
                            detail::join_columns(header) + ")");
  }
};

/// \brief Reads a numeric CSV file with a header line (as written by csv_writer; also
/// accepts CRLF and spaces around fields). invalid_parameter naming file, line and column
/// on a non-numeric field or a row of the wrong length; io_error if unreadable.
inline csv_table read_csv(const std::string& path) {
  const std::string text = read_file(path);
  csv_table t;
  std::size_t pos = 0, line_no = 0;
  auto trim = [](std::string_view s) {
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
    return s;
  };
  while (pos < text.size()) {
    std::size_t eol = text.find('\n', pos);
    if (eol == std::string::npos) eol = text.size();
    const std::string_view line = trim(std::string_view(text).substr(pos, eol - pos));
    pos = eol + 1;
    ++line_no;
    if (line.empty()) continue;
    std::vector<std::string_view> fields;
    std::size_t a = 0;
    while (true) {
      const std::size_t comma = line.find(',', a);
      fields.push_back(trim(line.substr(a, comma == std::string_view::npos ? std::string_view::npos : comma - a)));
      if (comma == std::string_view::npos) break;
      a = comma + 1;
    }
    if (t.header.empty()) {
      for (auto f : fields) t.header.emplace_back(f);
      t.columns.resize(t.header.size());
      continue;
    }
    if (fields.size() != t.header.size())
      throw invalid_parameter("hfdem: CSV file '" + path + "' line " + std::to_string(line_no) + " has " +
                              std::to_string(fields.size()) + " fields, the header has " +
                              std::to_string(t.header.size()));
    for (std::size_t c = 0; c < fields.size(); ++c) {
      double x = 0;
      const auto f = fields[c];
      const auto r = std::from_chars(f.data(), f.data() + f.size(), x);
      if (f.empty() || r.ec != std::errc() || r.ptr != f.data() + f.size())
        throw invalid_parameter("hfdem: CSV file '" + path + "' line " + std::to_string(line_no) + " column " +
                                std::to_string(c + 1) + " ('" + t.header[c] + "'): '" + std::string(f) +
                                "' is not a number");
      t.columns[c].push_back(x);
    }
  }
  if (t.header.empty()) throw invalid_parameter("hfdem: CSV file '" + path + "' has no header line");
  return t;
}

}  // namespace hfdem::io
