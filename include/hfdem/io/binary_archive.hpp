// SPDX-License-Identifier: MIT
/// \file The checkpoint container: named sections of raw bytes with a type descriptor, in one
/// versioned, checksummed file. Layout (little-endian):
///   "HFDEMCKP" | u32 format version | u32 content version | u64 file size | u64 section count
///   | section table (per section: u32 name length, name, u8 kind, 3 pad bytes, u32 element
///   size, u32 components, u64 element count, u64 payload offset, u64 payload bytes)
///   | payloads | u64 FNV-1a-64 checksum of every preceding byte.
/// `archive_writer` collects sections and writes `<path>.tmp`, then renames it over `path`,
/// keeping the file it replaces as `<path>.prev` (atomic_file.hpp), so a crash while
/// checkpointing never loses the last good checkpoint. `archive_reader` verifies the whole
/// file on open and refuses, with a `checkpoint_error` naming the file and the reason, a wrong
/// magic, an unknown format version, a wrong content version, a truncated file, a checksum
/// mismatch; `get` refuses a missing section or one whose element type/size differs, and
/// `expect_fields` a group of named fields ("<group>.<field>") with a missing or an extra field.
/// The content version is the caller's: bump it whenever the meaning of the sections changes.
#pragma once
#include <hfdem/core/error.hpp>
#include <hfdem/io/atomic_file.hpp>
#include <hfdem/io/error.hpp>

#include <Eigen/Core>

#include <bit>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace hfdem::io {

/// Version of the container layout above (not of its content).
inline constexpr std::uint32_t archive_format_version = 1;
/// The 8 bytes every checkpoint starts with.
inline constexpr char archive_magic[8] = {'H', 'F', 'D', 'E', 'M', 'C', 'K', 'P'};

namespace detail {

/// FNV-1a, 64-bit: h = (h xor byte) * 1099511628211, from 14695981039346656037.
inline std::uint64_t fnv1a64(const unsigned char* p, std::size_t n,
                             std::uint64_t h = 14695981039346656037ull) noexcept {
  for (std::size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= 1099511628211ull;
  }
  return h;
}

enum class archive_kind : std::uint8_t { raw = 0, signed_int = 1, unsigned_int = 2, floating = 3, boolean = 4, text = 5 };

/// Type descriptor stored with each section and compared on read.
struct archive_type {
  archive_kind kind = archive_kind::raw;
  std::uint32_t element_size = 0;  // bytes of one scalar (raw: of the whole item)
  std::uint32_t components = 1;    // scalars per item (Eigen: rows * cols)
  friend bool operator==(const archive_type&, const archive_type&) = default;
  std::size_t item_bytes() const { return std::size_t(element_size) * components; }
};

template <class T> struct is_eigen_fixed : std::false_type {};
template <class S, int R, int C, int O, int MR, int MC>
struct is_eigen_fixed<Eigen::Matrix<S, R, C, O, MR, MC>> : std::bool_constant<(R > 0 && C > 0)> {};

template <class S>
constexpr archive_kind scalar_kind() {
  if constexpr (std::is_same_v<S, bool>) return archive_kind::boolean;
  else if constexpr (std::is_floating_point_v<S>) return archive_kind::floating;
  else if constexpr (std::is_signed_v<S>) return archive_kind::signed_int;
  else return archive_kind::unsigned_int;
}

template <class T>
constexpr archive_type type_of() {
  if constexpr (is_eigen_fixed<T>::value) {
    using S = typename T::Scalar;
    static_assert(std::is_arithmetic_v<S>, "hfdem: archived Eigen matrices need an arithmetic scalar");
    static_assert(sizeof(T) == sizeof(S) * T::RowsAtCompileTime * T::ColsAtCompileTime,
                  "hfdem: archived Eigen matrix has padding");
    return {scalar_kind<S>(), sizeof(S), std::uint32_t(T::RowsAtCompileTime * T::ColsAtCompileTime)};
  } else if constexpr (std::is_arithmetic_v<T>) {
    return {scalar_kind<T>(), sizeof(T), 1};
  } else {
    return {archive_kind::raw, sizeof(T), 1};
  }
}

inline std::string describe(const archive_type& t) {
  static constexpr const char* names[] = {"raw", "int", "uint", "float", "bool", "char"};
  std::string s = std::to_string(t.components) + " x " + names[static_cast<int>(t.kind)] +
                  std::to_string(8 * t.element_size);
  return s + " (" + std::to_string(t.item_bytes()) + " bytes per item)";
}

inline void put_bytes(std::vector<unsigned char>& out, const void* p, std::size_t n) {
  const auto* b = static_cast<const unsigned char*>(p);
  out.insert(out.end(), b, b + n);
}
template <class U>
inline void put_pod(std::vector<unsigned char>& out, U v) { put_bytes(out, &v, sizeof v); }

}  // namespace detail

/// Types a section may hold: trivially copyable values, or fixed-size Eigen matrices.
template <class T>
concept Archivable = std::is_trivially_copyable_v<T> || detail::is_eigen_fixed<T>::value;

/// \brief Collects named sections, then writes them as one checkpoint file.
class archive_writer {
 public:
  /// \param content_version the caller's state-layout version, checked by archive_reader.
  explicit archive_writer(std::uint32_t content_version) : version_(content_version) {}

  /// An array section (positions, velocities, bond states, ...).
  template <Archivable T>
  void put(std::string_view name, std::span<const T> values) {
    add(name, detail::type_of<T>(), values.size(), values.data(), values.size() * sizeof(T));
  }
  template <Archivable T, class A>
  void put(std::string_view name, const std::vector<T, A>& values) {
    put(name, std::span<const T>(values.data(), values.size()));
  }
  /// A single value (time, step, a params struct).
  template <Archivable T>
  void put_scalar(std::string_view name, const T& value) {
    add(name, detail::type_of<T>(), 1, &value, sizeof(T));
  }
  /// A string (scenario text, the library version).
  void put_string(std::string_view name, std::string_view text) {
    add(name, {detail::archive_kind::text, 1, 1}, text.size(), text.data(), text.size());
  }

  std::size_t size() const noexcept { return sections_.size(); }

  /// The whole file as bytes.
  std::vector<unsigned char> serialize() const {
    std::vector<unsigned char> head;
    detail::put_bytes(head, archive_magic, 8);
    detail::put_pod<std::uint32_t>(head, archive_format_version);
    detail::put_pod<std::uint32_t>(head, version_);
    detail::put_pod<std::uint64_t>(head, 0);  // file size, patched below
    detail::put_pod<std::uint64_t>(head, sections_.size());
    std::size_t table = 0;
    for (const auto& s : sections_) table += 4 + s.name.size() + 4 + 4 + 4 + 8 + 8 + 8;
    std::uint64_t offset = head.size() + table;
    for (const auto& s : sections_) {
      detail::put_pod<std::uint32_t>(head, std::uint32_t(s.name.size()));
      detail::put_bytes(head, s.name.data(), s.name.size());
      const unsigned char kind_pad[4] = {static_cast<unsigned char>(s.type.kind), 0, 0, 0};
      detail::put_bytes(head, kind_pad, 4);
      detail::put_pod<std::uint32_t>(head, s.type.element_size);
      detail::put_pod<std::uint32_t>(head, s.type.components);
      detail::put_pod<std::uint64_t>(head, s.count);
      detail::put_pod<std::uint64_t>(head, offset);
      detail::put_pod<std::uint64_t>(head, s.bytes.size());
      offset += s.bytes.size();
    }
    for (const auto& s : sections_) detail::put_bytes(head, s.bytes.data(), s.bytes.size());
    const std::uint64_t file_size = head.size() + 8;
    std::memcpy(head.data() + 16, &file_size, 8);
    detail::put_pod<std::uint64_t>(head, detail::fnv1a64(head.data(), head.size()));
    return head;
  }

  /// \brief Writes the checkpoint to `path` atomically, keeping the replaced one as
  /// `<path>.prev`. On any failure `path` and `<path>.prev` are untouched (io_error).
  void write(const std::string& path, atomic_options opt = {.fsync = true, .keep_previous = true}) const {
    const std::vector<unsigned char> bytes = serialize();
    write_file_atomic(
        path,
        [&](std::FILE* f) {
          if (std::fwrite(bytes.data(), 1, bytes.size(), f) != bytes.size())
            detail::throw_io("write checkpoint", temporary_path(path));
        },
        opt);
  }

 private:
  static_assert(std::endian::native == std::endian::little, "hfdem: checkpoints assume a little-endian host");
  struct section {
    std::string name;
    detail::archive_type type;
    std::uint64_t count;
    std::vector<unsigned char> bytes;
  };
  void add(std::string_view name, detail::archive_type t, std::size_t count, const void* p, std::size_t n) {
    if (name.empty()) throw invalid_parameter("hfdem: parameter 'name' of a checkpoint section is empty");
    for (const auto& s : sections_)
      if (s.name == name)
        throw invalid_parameter("hfdem: parameter 'name': checkpoint section '" + std::string(name) + "' added twice");
    section s{std::string(name), t, count, {}};
    detail::put_bytes(s.bytes, p, n);
    sections_.push_back(std::move(s));
  }

  std::uint32_t version_;
  std::vector<section> sections_;
};

/// \brief Opens and verifies a checkpoint; typed access to its sections.
class archive_reader {
 public:
  /// Reads `path` whole and verifies it; checkpoint_error on any defect.
  archive_reader(std::string path, std::uint32_t expected_content_version) : path_(std::move(path)) {
    std::string raw;
    try {
      raw = read_file(path_);
    } catch (const io_error& e) {
      throw checkpoint_error(e.what());
    }
    bytes_.assign(raw.begin(), raw.end());
    verify(expected_content_version);
  }

  const std::string& path() const noexcept { return path_; }
  std::uint32_t content_version() const noexcept { return content_version_; }
  bool has(std::string_view name) const noexcept { return find(name) != nullptr; }
  /// Section names in file order.
  std::vector<std::string> names() const {
    std::vector<std::string> n;
    for (const auto& s : sections_) n.push_back(s.name);
    return n;
  }

  /// An array section as a vector of T; checkpoint_error if missing or of another type.
  template <Archivable T>
  std::vector<T> get(std::string_view name) const {
    static_assert(std::is_default_constructible_v<T>, "hfdem: archived types must be default constructible");
    const entry& s = checked(name, detail::type_of<T>());
    std::vector<T> out(s.count);
    if (s.nbytes > 0) std::memcpy(static_cast<void*>(out.data()), bytes_.data() + s.offset, s.nbytes);
    return out;
  }
  /// A single-value section.
  template <Archivable T>
  T get_scalar(std::string_view name) const {
    const entry& s = checked(name, detail::type_of<T>());
    if (s.count != 1)
      fail("section '" + std::string(name) + "' holds " + std::to_string(s.count) + " values, expected 1");
    T v{};
    std::memcpy(static_cast<void*>(&v), bytes_.data() + s.offset, sizeof(T));
    return v;
  }
  std::string get_string(std::string_view name) const {
    const entry& s = checked(name, {detail::archive_kind::text, 1, 1});
    return std::string(reinterpret_cast<const char*>(bytes_.data() + s.offset), s.nbytes);
  }

  /// \brief Checks a group of named fields, the sections "<group>.<field>": each of `fields`
  /// must be there and no other "<group>.*" section may be (checkpoint_error naming the first
  /// missing or extra field; `who` prefixes the reason, e.g. "hydraulic_fracture: ").
  void expect_fields(std::string_view group, std::span<const std::string_view> fields, std::string_view who = {}) const {
    const std::string prefix = std::string(group) + ".";
    for (const auto f : fields)
      if (!has(prefix + std::string(f)))
        fail(std::string(who) + "field '" + std::string(f) + "' of '" + std::string(group) + "' is missing");
    for (const auto& s : sections_) {
      if (s.name.size() <= prefix.size() || s.name.compare(0, prefix.size(), prefix) != 0) continue;
      const std::string_view f = std::string_view(s.name).substr(prefix.size());
      bool known = false;
      for (const auto k : fields) known = known || k == f;
      if (!known) fail(std::string(who) + "unknown field '" + std::string(f) + "' in '" + std::string(group) + "'");
    }
  }

 private:
  struct entry {
    std::string name;
    detail::archive_type type;
    std::uint64_t count = 0, offset = 0, nbytes = 0;
  };

  [[noreturn]] void fail(const std::string& why) const {
    throw checkpoint_error("hfdem: checkpoint '" + path_ + "' refused: " + why);
  }
  template <class U>
  U read_at(std::size_t at) const {
    U v;
    std::memcpy(&v, bytes_.data() + at, sizeof(U));
    return v;
  }
  const entry* find(std::string_view name) const noexcept {
    for (const auto& s : sections_)
      if (s.name == name) return &s;
    return nullptr;
  }
  const entry& checked(std::string_view name, const detail::archive_type& want) const {
    const entry* s = find(name);
    if (!s) {
      std::string list;
      for (const auto& e : sections_) list += (list.empty() ? "" : ", ") + e.name;
      fail("no section '" + std::string(name) + "' (sections: " + list + ")");
    }
    if (!(s->type == want))
      fail("section '" + std::string(name) + "' holds " + detail::describe(s->type) + ", requested " +
           detail::describe(want));
    return *s;
  }

  void verify(std::uint32_t expected) {
    constexpr std::size_t fixed = 32, trailer = 8;
    const std::size_t n = bytes_.size();
    if (n < 8 || std::memcmp(bytes_.data(), archive_magic, 8) != 0)
      fail(n < 8 ? "truncated (" + std::to_string(n) + " bytes, not even the magic)"
                 : "not an hfdem checkpoint (wrong magic, expected \"HFDEMCKP\")");
    if (n < fixed + trailer) fail("truncated (" + std::to_string(n) + " bytes, header incomplete)");
    const auto format = read_at<std::uint32_t>(8);
    if (format != archive_format_version)
      fail("container format version " + std::to_string(format) + ", this build reads version " +
           std::to_string(archive_format_version));
    const auto declared = read_at<std::uint64_t>(16);
    if (declared > n) fail("truncated (" + std::to_string(n) + " bytes, header declares " + std::to_string(declared) + ")");
    if (declared < n) fail("corrupt (" + std::to_string(n) + " bytes, header declares " + std::to_string(declared) + ")");
    const auto stored = read_at<std::uint64_t>(n - trailer);
    if (stored != detail::fnv1a64(bytes_.data(), n - trailer)) fail("checksum mismatch (file corrupt)");
    content_version_ = read_at<std::uint32_t>(12);
    if (content_version_ != expected)
      fail("content version " + std::to_string(content_version_) + ", this build reads version " +
           std::to_string(expected) +
           (content_version_ < expected ? " (written by an older build, whose layout this build does not read: rerun "
                                          "from the start)"
                                        : " (written by a newer build)"));
    const auto count = read_at<std::uint64_t>(24);
    std::size_t at = fixed;
    const std::size_t end = n - trailer;
    auto need = [&](std::size_t k) {
      if (at + k > end) fail("corrupt section table");
    };
    for (std::uint64_t i = 0; i < count; ++i) {
      entry e;
      need(4);
      const auto len = read_at<std::uint32_t>(at);
      at += 4;
      need(len);
      e.name.assign(reinterpret_cast<const char*>(bytes_.data() + at), len);
      at += len;
      need(4 + 4 + 4 + 8 + 8 + 8);
      e.type.kind = static_cast<detail::archive_kind>(bytes_[at]);
      at += 4;
      e.type.element_size = read_at<std::uint32_t>(at); at += 4;
      e.type.components = read_at<std::uint32_t>(at); at += 4;
      e.count = read_at<std::uint64_t>(at); at += 8;
      e.offset = read_at<std::uint64_t>(at); at += 8;
      e.nbytes = read_at<std::uint64_t>(at); at += 8;
      if (e.offset > end || e.nbytes > end - e.offset || e.count * e.type.item_bytes() != e.nbytes)
        fail("section '" + e.name + "' has inconsistent size or offset");
      sections_.push_back(std::move(e));
    }
  }

  std::string path_;
  std::vector<unsigned char> bytes_;
  std::vector<entry> sections_;
  std::uint32_t content_version_ = 0;
};

}  // namespace hfdem::io
