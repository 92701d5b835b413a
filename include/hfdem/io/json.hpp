// SPDX-License-Identifier: MIT
/// \file A small JSON value type for run summaries and parameter files: null, bool, number
/// (a double; integers are exact up to 2^53), string, array, and object with keys kept in
/// insertion order. `to_json()` writes it (pretty by default, RFC 8259 string escaping,
/// numbers in shortest round-trip form so a re-read value is bit-identical, NaN and
/// infinities written as null); `parse_json()` reads it back and refuses malformed input
/// with a `json_error` giving line, column and byte offset. `write_json_atomic()` replaces a
/// file atomically (atomic_file.hpp) so summary.json is never seen half-written.
#pragma once
#include <hfdem/core/error.hpp>
#include <hfdem/io/atomic_file.hpp>

#include <charconv>
#include <concepts>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace hfdem::io {

/// Malformed JSON text, or a value used as the wrong kind. For parse errors line() and
/// column() (1-based) and offset() (0-based byte) locate the problem.
struct json_error : hfdem::invalid_parameter {
  json_error(const std::string& msg, std::size_t offset = 0, std::size_t line = 0, std::size_t column = 0)
      : hfdem::invalid_parameter(msg), offset_(offset), line_(line), column_(column) {}
  std::size_t offset() const noexcept { return offset_; }
  std::size_t line() const noexcept { return line_; }
  std::size_t column() const noexcept { return column_; }

 private:
  std::size_t offset_, line_, column_;
};

enum class json_kind : std::uint8_t { null, boolean, number, string, array, object };

/// One JSON value. Build objects with `v["key"] = x` (a null value becomes an object) and
/// arrays with `v.push_back(x)` (a null value becomes an array).
class json_value {
 public:
  json_value() = default;
  json_value(std::nullptr_t) {}
  json_value(bool b) : kind_(json_kind::boolean), bool_(b) {}
  template <class T>
    requires(std::is_arithmetic_v<T> && !std::is_same_v<T, bool>)
  json_value(T x) : kind_(json_kind::number), num_(static_cast<double>(x)) {}
  json_value(const char* s) : kind_(json_kind::string), str_(s) {}
  json_value(std::string s) : kind_(json_kind::string), str_(std::move(s)) {}
  json_value(std::string_view s) : kind_(json_kind::string), str_(s) {}

  /// An empty array, or an array of the given elements.
  static json_value array(std::initializer_list<json_value> items = {}) {
    json_value v;
    v.kind_ = json_kind::array;
    v.items_.assign(items.begin(), items.end());
    return v;
  }
  /// An array of numbers (a time series, a list of seeds).
  template <class T>
    requires std::is_arithmetic_v<T>
  static json_value array_of(const std::vector<T>& xs) {
    json_value v = array();
    v.items_.reserve(xs.size());
    for (const T& x : xs) v.items_.emplace_back(x);
    return v;
  }
  /// An empty object.
  static json_value object() {
    json_value v;
    v.kind_ = json_kind::object;
    return v;
  }

  json_kind kind() const noexcept { return kind_; }
  bool is_null() const noexcept { return kind_ == json_kind::null; }
  bool is_bool() const noexcept { return kind_ == json_kind::boolean; }
  bool is_number() const noexcept { return kind_ == json_kind::number; }
  bool is_string() const noexcept { return kind_ == json_kind::string; }
  bool is_array() const noexcept { return kind_ == json_kind::array; }
  bool is_object() const noexcept { return kind_ == json_kind::object; }

  bool as_bool() const { expect(json_kind::boolean); return bool_; }
  double as_number() const { expect(json_kind::number); return num_; }
  /// The number as an integer; json_error if it is not integral or out of range.
  std::int64_t as_int() const {
    expect(json_kind::number);
    if (!(num_ == std::floor(num_)) || std::abs(num_) > 9007199254740992.0)
      throw json_error("hfdem: JSON number " + std::to_string(num_) + " is not an exact integer");
    return static_cast<std::int64_t>(num_);
  }
  const std::string& as_string() const { expect(json_kind::string); return str_; }

  /// Number of elements (array) or members (object); 0 for scalars.
  std::size_t size() const noexcept { return is_array() || is_object() ? items_.size() : 0; }

  // --- arrays
  void push_back(json_value v) {
    if (is_null()) kind_ = json_kind::array;
    expect(json_kind::array);
    items_.push_back(std::move(v));
  }
  const json_value& at(std::size_t i) const {
    expect(json_kind::array);
    if (i >= items_.size())
      throw json_error("hfdem: JSON array index " + std::to_string(i) + " out of range (size " +
                       std::to_string(items_.size()) + ")");
    return items_[i];
  }
  json_value& at(std::size_t i) { return const_cast<json_value&>(std::as_const(*this).at(i)); }
  template <std::integral I>
  const json_value& operator[](I i) const { return at(static_cast<std::size_t>(i)); }
  template <std::integral I>
  json_value& operator[](I i) { return at(static_cast<std::size_t>(i)); }

  // --- objects
  /// The member `key`, inserted as null if missing (a null value becomes an object).
  json_value& operator[](std::string_view key) {
    if (is_null()) kind_ = json_kind::object;
    expect(json_kind::object);
    for (std::size_t i = 0; i < keys_.size(); ++i)
      if (keys_[i] == key) return items_[i];
    keys_.emplace_back(key);
    items_.emplace_back();
    return items_.back();
  }
  json_value& operator[](const char* key) { return (*this)[std::string_view(key)]; }
  /// The member `key`, or nullptr.
  const json_value* find(std::string_view key) const {
    if (!is_object()) return nullptr;
    for (std::size_t i = 0; i < keys_.size(); ++i)
      if (keys_[i] == key) return &items_[i];
    return nullptr;
  }
  bool contains(std::string_view key) const { return find(key) != nullptr; }
  /// The member `key`; json_error naming the key if it is missing.
  const json_value& at(std::string_view key) const {
    expect(json_kind::object);
    if (const json_value* v = find(key)) return *v;
    throw json_error("hfdem: JSON object has no member '" + std::string(key) + "'");
  }
  /// Member keys in insertion order (objects only).
  const std::vector<std::string>& keys() const { expect(json_kind::object); return keys_; }
  /// Elements (array) or member values in key order (object).
  const std::vector<json_value>& items() const {
    if (!is_array() && !is_object()) expect(json_kind::array);
    return items_;
  }

  friend bool operator==(const json_value& a, const json_value& b) {
    if (a.kind_ != b.kind_) return false;
    switch (a.kind_) {
      case json_kind::null: return true;
      case json_kind::boolean: return a.bool_ == b.bool_;
      case json_kind::number: return a.num_ == b.num_ || (std::isnan(a.num_) && std::isnan(b.num_));
      case json_kind::string: return a.str_ == b.str_;
      case json_kind::array: return a.items_ == b.items_;
      case json_kind::object: return a.keys_ == b.keys_ && a.items_ == b.items_;
    }
    return false;
  }

 private:
  static const char* kind_name(json_kind k) {
    constexpr const char* names[] = {"null", "boolean", "number", "string", "array", "object"};
    return names[static_cast<int>(k)];
  }
  void expect(json_kind k) const {
    if (kind_ != k)
      throw json_error(std::string("hfdem: JSON value is ") + kind_name(kind_) + ", expected " + kind_name(k));
  }

  json_kind kind_ = json_kind::null;
  bool bool_ = false;
  double num_ = 0.0;
  std::string str_;
  std::vector<json_value> items_;      // array elements or object member values
  std::vector<std::string> keys_;      // object member keys, parallel to items_
};

namespace detail {

inline void json_append_number(std::string& out, double x) {
  if (!std::isfinite(x)) {  // JSON has no NaN/inf
    out += "null";
    return;
  }
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);  // shortest round-trip form
  out.append(buf, r.ptr);
}

inline void json_append_string(std::string& out, std::string_view s) {
  static constexpr char hex[] = "0123456789abcdef";
  out += '"';
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\b': out += "\\b"; break;
      case '\f': out += "\\f"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      default:
        if (c < 0x20) {
          out += "\\u00";
          out += hex[c >> 4];
          out += hex[c & 15];
        } else {
          out += ch;  // UTF-8 passes through unchanged
        }
    }
  }
  out += '"';
}

inline bool json_is_scalar(const json_value& v) { return !v.is_array() && !v.is_object(); }

inline void json_write(std::string& out, const json_value& v, int indent, int level) {
  auto newline = [&](int lvl) {
    if (indent < 0) return;
    out += '\n';
    out.append(static_cast<std::size_t>(indent * lvl), ' ');
  };
  switch (v.kind()) {
    case json_kind::null: out += "null"; return;
    case json_kind::boolean: out += v.as_bool() ? "true" : "false"; return;
    case json_kind::number: json_append_number(out, v.as_number()); return;
    case json_kind::string: json_append_string(out, v.as_string()); return;
    case json_kind::array: {
      const auto& items = v.items();
      if (items.empty()) { out += "[]"; return; }
      bool flat = true;  // arrays of scalars stay on one line: readable series
      for (const auto& x : items) flat = flat && json_is_scalar(x);
      out += '[';
      for (std::size_t i = 0; i < items.size(); ++i) {
        if (i > 0) out += indent >= 0 && flat ? ", " : ",";
        if (!flat) newline(level + 1);
        json_write(out, items[i], indent, level + 1);
      }
      if (!flat) newline(level);
      out += ']';
      return;
    }
    case json_kind::object: {
      const auto& keys = v.keys();
      const auto& items = v.items();
      if (keys.empty()) { out += "{}"; return; }
      out += '{';
      for (std::size_t i = 0; i < keys.size(); ++i) {
        if (i > 0) out += ',';
        newline(level + 1);
        json_append_string(out, keys[i]);
        out += indent >= 0 ? ": " : ":";
        json_write(out, items[i], indent, level + 1);
      }
      newline(level);
      out += '}';
      return;
    }
  }
}

class json_parser {
 public:
  explicit json_parser(std::string_view text) : s_(text) {}

  json_value parse_document() {
    skip_ws();
    json_value v = parse_value(0);
    skip_ws();
    if (pos_ != s_.size()) fail("unexpected text after the JSON value");
    return v;
  }

 private:
  static constexpr int max_depth = 256;

  [[noreturn]] void fail(const std::string& what) const { fail_at(pos_, what); }
  [[noreturn]] void fail_at(std::size_t at, const std::string& what) const {
    std::size_t line = 1, col = 1;
    for (std::size_t i = 0; i < at && i < s_.size(); ++i) {
      if (s_[i] == '\n') { ++line; col = 1; } else { ++col; }
    }
    throw json_error("hfdem: JSON parse error at line " + std::to_string(line) + ", column " +
                         std::to_string(col) + " (offset " + std::to_string(at) + "): " + what,
                     at, line, col);
  }
  static std::string describe(char c) {
    if (static_cast<unsigned char>(c) < 0x20) return "control character";
    return std::string("'") + c + "'";
  }

  void skip_ws() {
    while (pos_ < s_.size() && (s_[pos_] == ' ' || s_[pos_] == '\t' || s_[pos_] == '\n' || s_[pos_] == '\r'))
      ++pos_;
  }
  bool at_end() const { return pos_ >= s_.size(); }

  json_value parse_value(int depth) {
    if (depth > max_depth) fail("nesting deeper than " + std::to_string(max_depth));
    if (at_end()) fail("unexpected end of input, expected a value");
    const char c = s_[pos_];
    switch (c) {
      case '{': return parse_object(depth);
      case '[': return parse_array(depth);
      case '"': return json_value(parse_string());
      case 't': literal("true"); return json_value(true);
      case 'f': literal("false"); return json_value(false);
      case 'n': literal("null"); return json_value();
      default:
        if (c == '-' || (c >= '0' && c <= '9')) return json_value(parse_number());
        fail("unexpected " + describe(c) + ", expected a value");
    }
  }

  void literal(std::string_view word) {
    if (s_.substr(pos_, word.size()) != word) fail("invalid literal, expected '" + std::string(word) + "'");
    pos_ += word.size();
  }

  double parse_number() {
    const std::size_t start = pos_;
    auto digit = [&] { return !at_end() && s_[pos_] >= '0' && s_[pos_] <= '9'; };
    if (s_[pos_] == '-') ++pos_;
    if (!digit()) fail("expected a digit in number");
    if (s_[pos_] == '0') {
      ++pos_;
      if (digit()) fail("leading zeros are not allowed in numbers");
    } else {
      while (digit()) ++pos_;
    }
    if (!at_end() && s_[pos_] == '.') {
      ++pos_;
      if (!digit()) fail("expected a digit after the decimal point");
      while (digit()) ++pos_;
    }
    if (!at_end() && (s_[pos_] == 'e' || s_[pos_] == 'E')) {
      ++pos_;
      if (!at_end() && (s_[pos_] == '+' || s_[pos_] == '-')) ++pos_;
      if (!digit()) fail("expected a digit in the exponent");
      while (digit()) ++pos_;
    }
    double x = 0;
    const auto r = std::from_chars(s_.data() + start, s_.data() + pos_, x);
    if (r.ec == std::errc::result_out_of_range) fail_at(start, "number out of the range of a double");
    if (r.ec != std::errc() || r.ptr != s_.data() + pos_) fail_at(start, "invalid number");
    return x;
  }

  unsigned parse_hex4() {
    if (pos_ + 4 > s_.size()) fail("truncated \\u escape");
    unsigned v = 0;
    for (int i = 0; i < 4; ++i) {
      const char c = s_[pos_++];
      v <<= 4;
      if (c >= '0' && c <= '9') v |= unsigned(c - '0');
      else if (c >= 'a' && c <= 'f') v |= unsigned(c - 'a' + 10);
      else if (c >= 'A' && c <= 'F') v |= unsigned(c - 'A' + 10);
      else { --pos_; fail("invalid hex digit in \\u escape"); }
    }
    return v;
  }

  static void append_utf8(std::string& out, unsigned cp) {
    if (cp < 0x80) {
      out += char(cp);
    } else if (cp < 0x800) {
      out += char(0xC0 | (cp >> 6));
      out += char(0x80 | (cp & 0x3F));
    } else if (cp < 0x10000) {
      out += char(0xE0 | (cp >> 12));
      out += char(0x80 | ((cp >> 6) & 0x3F));
      out += char(0x80 | (cp & 0x3F));
    } else {
      out += char(0xF0 | (cp >> 18));
      out += char(0x80 | ((cp >> 12) & 0x3F));
      out += char(0x80 | ((cp >> 6) & 0x3F));
      out += char(0x80 | (cp & 0x3F));
    }
  }

  std::string parse_string() {
    const std::size_t open = pos_;
    ++pos_;  // opening quote
    std::string out;
    while (true) {
      if (at_end()) fail_at(open, "unterminated string");
      const char c = s_[pos_];
      if (c == '"') { ++pos_; return out; }
      if (static_cast<unsigned char>(c) < 0x20) fail("unescaped control character in string");
      if (c != '\\') { out += c; ++pos_; continue; }
      ++pos_;
      if (at_end()) fail_at(open, "unterminated string");
      const char e = s_[pos_++];
      switch (e) {
        case '"': out += '"'; break;
        case '\\': out += '\\'; break;
        case '/': out += '/'; break;
        case 'b': out += '\b'; break;
        case 'f': out += '\f'; break;
        case 'n': out += '\n'; break;
        case 'r': out += '\r'; break;
        case 't': out += '\t'; break;
        case 'u': {
          unsigned cp = parse_hex4();
          if (cp >= 0xD800 && cp <= 0xDBFF) {  // high surrogate: a low one must follow
            if (s_.substr(pos_, 2) != "\\u") fail("unpaired UTF-16 surrogate in \\u escape");
            pos_ += 2;
            const unsigned lo = parse_hex4();
            if (lo < 0xDC00 || lo > 0xDFFF) fail("invalid UTF-16 low surrogate in \\u escape");
            cp = 0x10000 + ((cp - 0xD800) << 10) + (lo - 0xDC00);
          } else if (cp >= 0xDC00 && cp <= 0xDFFF) {
            fail("unpaired UTF-16 surrogate in \\u escape");
          }
          append_utf8(out, cp);
          break;
        }
        default: --pos_; fail("invalid escape sequence \\" + std::string(1, e));
      }
    }
  }

  json_value parse_array(int depth) {
    ++pos_;  // [
    json_value arr = json_value::array();
    skip_ws();
    if (!at_end() && s_[pos_] == ']') { ++pos_; return arr; }
    while (true) {
      skip_ws();
      arr.push_back(parse_value(depth + 1));
      skip_ws();
      if (at_end()) fail("unexpected end of input, expected ',' or ']' in array");
      if (s_[pos_] == ',') { ++pos_; continue; }
      if (s_[pos_] == ']') { ++pos_; return arr; }
      fail("unexpected " + describe(s_[pos_]) + ", expected ',' or ']' in array");
    }
  }

  json_value parse_object(int depth) {
    ++pos_;  // {
    json_value obj = json_value::object();
    skip_ws();
    if (!at_end() && s_[pos_] == '}') { ++pos_; return obj; }
    while (true) {
      skip_ws();
      if (at_end()) fail("unexpected end of input, expected a member name");
      if (s_[pos_] != '"') fail("unexpected " + describe(s_[pos_]) + ", expected a member name in quotes");
      const std::size_t key_at = pos_;
      std::string key = parse_string();
      if (obj.contains(key)) fail_at(key_at, "duplicate member name '" + key + "'");
      skip_ws();
      if (at_end() || s_[pos_] != ':') fail("expected ':' after member name");
      ++pos_;
      skip_ws();
      obj[key] = parse_value(depth + 1);
      skip_ws();
      if (at_end()) fail("unexpected end of input, expected ',' or '}' in object");
      if (s_[pos_] == ',') { ++pos_; continue; }
      if (s_[pos_] == '}') { ++pos_; return obj; }
      fail("unexpected " + describe(s_[pos_]) + ", expected ',' or '}' in object");
    }
  }

  std::string_view s_;
  std::size_t pos_ = 0;
};

}  // namespace detail

/// \brief JSON text of `v`: `indent` spaces per level (arrays of scalars on one line), or
/// compact with `indent < 0`. Numbers in shortest round-trip form; NaN/inf as null.
inline std::string to_json(const json_value& v, int indent = 2) {
  std::string out;
  detail::json_write(out, v, indent, 0);
  return out;
}

/// \brief Parses JSON text (RFC 8259; duplicate member names refused). Throws json_error with
/// line, column and offset on malformed input.
inline json_value parse_json(std::string_view text) { return detail::json_parser(text).parse_document(); }

/// Reads and parses a JSON file; io_error if unreadable, json_error (naming the file) if malformed.
inline json_value read_json_file(const std::string& path) {
  const std::string text = read_file(path);
  try {
    return parse_json(text);
  } catch (const json_error& e) {
    throw json_error(std::string(e.what()) + " in file '" + path + "'", e.offset(), e.line(), e.column());
  }
}

/// Writes `v` (pretty, with a final newline) to `path` atomically: temp file + rename.
inline void write_json_atomic(const std::string& path, const json_value& v, atomic_options opt = {}) {
  write_file_atomic(path, to_json(v) + "\n", opt);
}

}  // namespace hfdem::io
