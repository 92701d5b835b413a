// SPDX-License-Identifier: MIT
/// \file Generic VTK XML PolyData (.vtp) writer. `vtk_polydata` collects points (always 3
/// components; 2D points get z = 0), optional Verts / Lines / Polys connectivity (VTK's
/// convention: `offsets[i]` is the end of cell i in `connectivity`), any number of PointData,
/// CellData and FieldData arrays (Float64, Float32, Int32, Int64, UInt8, UInt32, UInt64; 1 to
/// 9 components), and writes them atomically either as `encoding::binary_appended` (default:
/// one `<AppendedData encoding="base64">` block, each array preceded by its UInt64 byte count,
/// header and data base64-encoded separately, `offset` counted in base64 characters from the
/// `_`) or `encoding::ascii`. CellData arrays run over Verts, then Lines, then Polys, the
/// order VTK numbers cells in. ParaView opens the file directly, or through a .pvd (pvd.hpp).
#pragma once
#include <hfdem/core/error.hpp>
#include <hfdem/io/atomic_file.hpp>

#include <Eigen/Core>

#include <bit>
#include <charconv>
#include <concepts>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace hfdem::io {

/// How the arrays of a .vtp file are stored.
enum class encoding {
  binary_appended,  ///< base64 AppendedData block, exact binary values (default)
  ascii             ///< human-readable text (shortest round-trip numbers); larger files
};

/// Element types a VTK array may hold.
template <class T>
concept VtkScalar = std::same_as<T, double> || std::same_as<T, float> || std::same_as<T, std::int32_t> ||
                    std::same_as<T, std::int64_t> || std::same_as<T, std::uint8_t> ||
                    std::same_as<T, std::uint32_t> || std::same_as<T, std::uint64_t>;

namespace detail {

template <class T>
constexpr const char* vtk_type_name() {
  if constexpr (std::is_same_v<T, double>) return "Float64";
  else if constexpr (std::is_same_v<T, float>) return "Float32";
  else if constexpr (std::is_same_v<T, std::int32_t>) return "Int32";
  else if constexpr (std::is_same_v<T, std::int64_t>) return "Int64";
  else if constexpr (std::is_same_v<T, std::uint8_t>) return "UInt8";
  else if constexpr (std::is_same_v<T, std::uint32_t>) return "UInt32";
  else return "UInt64";
}

/// One DataArray: raw little-endian bytes plus what is needed to print them as text.
struct vtk_array {
  std::string name;
  std::string type;  // VTK type name
  int components = 1;
  std::size_t tuples = 0;
  std::vector<unsigned char> bytes;
  void (*append_ascii)(std::string&, const unsigned char*, std::size_t) = nullptr;  // (out, bytes, count)
};

template <class T>
void vtk_append_ascii(std::string& out, const unsigned char* p, std::size_t n) {
  char buf[32];
  for (std::size_t i = 0; i < n; ++i) {
    T x;
    std::memcpy(&x, p + i * sizeof(T), sizeof(T));
    if (i > 0) out += (i % 9 == 0) ? '\n' : ' ';
    std::to_chars_result r;
    if constexpr (std::is_same_v<T, std::uint8_t>) r = std::to_chars(buf, buf + sizeof buf, unsigned(x));
    else r = std::to_chars(buf, buf + sizeof buf, x);
    out.append(buf, r.ptr);
  }
}

template <class T>
vtk_array make_vtk_array(std::string name, std::span<const T> data, int ncomp) {
  vtk_array a;
  a.name = std::move(name);
  a.type = vtk_type_name<T>();
  a.components = ncomp;
  a.tuples = data.size() / static_cast<std::size_t>(ncomp);
  a.bytes.resize(data.size_bytes());
  if (!data.empty()) std::memcpy(a.bytes.data(), data.data(), data.size_bytes());
  a.append_ascii = &vtk_append_ascii<T>;
  return a;
}

inline void base64_append(std::string& out, const unsigned char* p, std::size_t n) {
  static constexpr char tbl[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::size_t i = 0;
  for (; i + 3 <= n; i += 3) {
    const unsigned v = (unsigned(p[i]) << 16) | (unsigned(p[i + 1]) << 8) | unsigned(p[i + 2]);
    out += tbl[(v >> 18) & 63]; out += tbl[(v >> 12) & 63]; out += tbl[(v >> 6) & 63]; out += tbl[v & 63];
  }
  if (n - i == 1) {
    const unsigned v = unsigned(p[i]) << 16;
    out += tbl[(v >> 18) & 63]; out += tbl[(v >> 12) & 63]; out += "==";
  } else if (n - i == 2) {
    const unsigned v = (unsigned(p[i]) << 16) | (unsigned(p[i + 1]) << 8);
    out += tbl[(v >> 18) & 63]; out += tbl[(v >> 12) & 63]; out += tbl[(v >> 6) & 63]; out += '=';
  }
}

inline std::string xml_escape(std::string_view s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      case '\'': o += "&apos;"; break;
      default: o += c;
    }
  }
  return o;
}

/// Cell block (Verts, Lines or Polys) in VTK's offsets/connectivity form.
struct vtk_cells {
  std::vector<std::int64_t> offsets, connectivity;
  std::size_t size() const noexcept { return offsets.size(); }
};

}  // namespace detail

/// \brief Builder for one .vtp file. Set the points first (they fix the tuple count of
/// point arrays), then cells, then arrays; write() validates cell-array lengths.
class vtk_polydata {
 public:
  // ---------------------------------------------------------------- points
  /// Interleaved coordinates, `dim` (2 or 3) per point [m].
  void set_points(std::span<const double> coords, int dim) {
    if (dim != 2 && dim != 3) throw_invalid("dim", dim, "{2, 3}");
    if (coords.size() % static_cast<std::size_t>(dim) != 0)
      throw invalid_parameter("hfdem: parameter 'coords' has " + std::to_string(coords.size()) +
                              " values, not a multiple of dim = " + std::to_string(dim));
    const std::size_t n = coords.size() / static_cast<std::size_t>(dim);
    points_.assign(3 * n, 0.0);
    for (std::size_t i = 0; i < n; ++i)
      for (int k = 0; k < dim; ++k) points_[3 * i + k] = coords[i * dim + k];
    npoints_ = n;
    points_set_ = true;
  }
  /// Separate coordinate arrays [m]; `z` empty for 2D.
  void set_points(std::span<const double> x, std::span<const double> y, std::span<const double> z = {}) {
    if (y.size() != x.size()) throw_size("y", y.size(), x.size());
    if (!z.empty() && z.size() != x.size()) throw_size("z", z.size(), x.size());
    points_.assign(3 * x.size(), 0.0);
    for (std::size_t i = 0; i < x.size(); ++i) {
      points_[3 * i] = x[i];
      points_[3 * i + 1] = y[i];
      if (!z.empty()) points_[3 * i + 2] = z[i];
    }
    npoints_ = x.size();
    points_set_ = true;
  }
  /// Fixed-size Eigen vectors (2D or 3D, any floating scalar) [m].
  template <class S, int R>
    requires(std::is_floating_point_v<S> && (R == 2 || R == 3))
  void set_points(std::span<const Eigen::Matrix<S, R, 1>> pts) {
    points_.assign(3 * pts.size(), 0.0);
    for (std::size_t i = 0; i < pts.size(); ++i)
      for (int k = 0; k < R; ++k) points_[3 * i + k] = static_cast<double>(pts[i][k]);
    npoints_ = pts.size();
    points_set_ = true;
  }
  template <class S, int R, class A>
  void set_points(const std::vector<Eigen::Matrix<S, R, 1>, A>& pts) {
    set_points(std::span<const Eigen::Matrix<S, R, 1>>(pts.data(), pts.size()));
  }

  std::size_t number_of_points() const noexcept { return npoints_; }
  std::size_t number_of_cells() const noexcept { return verts_.size() + lines_.size() + polys_.size(); }

  // ---------------------------------------------------------------- cells
  /// One vertex cell per point (particles, crack locations): makes points visible as such.
  void set_verts_all() {
    require_points("set_verts_all");
    verts_.offsets.resize(npoints_);
    verts_.connectivity.resize(npoints_);
    for (std::size_t i = 0; i < npoints_; ++i) {
      verts_.connectivity[i] = static_cast<std::int64_t>(i);
      verts_.offsets[i] = static_cast<std::int64_t>(i + 1);
    }
  }
  /// Vertex cells in VTK form (offsets = end of each cell in connectivity).
  template <std::integral I, std::integral J>
  void set_verts(std::span<const I> offsets, std::span<const J> connectivity) {
    verts_ = make_cells("verts", offsets, connectivity);
  }
  /// Polylines in VTK form.
  template <std::integral I, std::integral J>
  void set_lines(std::span<const I> offsets, std::span<const J> connectivity) {
    lines_ = make_cells("lines", offsets, connectivity);
  }
  /// Two-point lines from index pairs (i0, j0, i1, j1, ...): contacts, bonds, pipes.
  template <std::integral I>
  void set_line_segments(std::span<const I> pairs) {
    if (pairs.size() % 2 != 0)
      throw invalid_parameter("hfdem: parameter 'pairs' has an odd number of indices (" +
                              std::to_string(pairs.size()) + ")");
    std::vector<std::int64_t> off(pairs.size() / 2);
    for (std::size_t i = 0; i < off.size(); ++i) off[i] = static_cast<std::int64_t>(2 * i + 2);
    lines_ = make_cells("pairs", std::span<const std::int64_t>(off), pairs);
  }
  template <std::integral I>
  void set_line_segments(const std::vector<I>& pairs) { set_line_segments(std::span<const I>(pairs)); }
  /// Polygons in VTK form (pore domains).
  template <std::integral I, std::integral J>
  void set_polys(std::span<const I> offsets, std::span<const J> connectivity) {
    polys_ = make_cells("polys", offsets, connectivity);
  }
  template <std::integral I, std::integral J>
  void set_polys(const std::vector<I>& offsets, const std::vector<J>& connectivity) {
    set_polys(std::span<const I>(offsets), std::span<const J>(connectivity));
  }
  template <std::integral I, std::integral J>
  void set_lines(const std::vector<I>& offsets, const std::vector<J>& connectivity) {
    set_lines(std::span<const I>(offsets), std::span<const J>(connectivity));
  }

  // ---------------------------------------------------------------- arrays
  /// A PointData array: `ncomp` (1-9) values per point, interleaved.
  template <VtkScalar T>
  void add_point_array(std::string name, std::span<const T> data, int ncomp = 1) {
    require_points("add_point_array");
    check_array(name, data.size(), ncomp, npoints_, point_data_, "points");
    point_data_.push_back(detail::make_vtk_array(std::move(name), data, ncomp));
  }
  template <VtkScalar T>
  void add_point_array(std::string name, const std::vector<T>& data, int ncomp = 1) {
    add_point_array(std::move(name), std::span<const T>(data), ncomp);
  }
  /// A CellData array over Verts, Lines, Polys in that order; the cell count is checked by write().
  template <VtkScalar T>
  void add_cell_array(std::string name, std::span<const T> data, int ncomp = 1) {
    check_array(name, data.size(), ncomp, std::size_t(-1), cell_data_, "cells");
    cell_data_.push_back(detail::make_vtk_array(std::move(name), data, ncomp));
  }
  template <VtkScalar T>
  void add_cell_array(std::string name, const std::vector<T>& data, int ncomp = 1) {
    add_cell_array(std::move(name), std::span<const T>(data), ncomp);
  }
  /// Eigen vectors (2D padded with z = 0) as a 3-component point or cell array.
  template <class S, int R>
    requires(std::is_floating_point_v<S> && (R == 2 || R == 3))
  void add_point_vectors(std::string name, std::span<const Eigen::Matrix<S, R, 1>> v) {
    const auto flat = pad3(v);
    add_point_array(std::move(name), std::span<const double>(flat), 3);
  }
  template <class S, int R>
    requires(std::is_floating_point_v<S> && (R == 2 || R == 3))
  void add_cell_vectors(std::string name, std::span<const Eigen::Matrix<S, R, 1>> v) {
    const auto flat = pad3(v);
    add_cell_array(std::move(name), std::span<const double>(flat), 3);
  }
  /// Square Eigen tensors (2x2 padded into 3x3) as a 9-component point array, row-major
  /// (ParaView shows 9-component arrays as tensors).
  template <class S, int R>
    requires(std::is_floating_point_v<S> && (R == 2 || R == 3))
  void add_point_tensors(std::string name, std::span<const Eigen::Matrix<S, R, R>> t) {
    std::vector<double> flat(9 * t.size(), 0.0);
    for (std::size_t i = 0; i < t.size(); ++i)
      for (int r = 0; r < R; ++r)
        for (int c = 0; c < R; ++c) flat[9 * i + 3 * r + c] = static_cast<double>(t[i](r, c));
    add_point_array(std::move(name), std::span<const double>(flat), 9);
  }
  /// Simulated time [s] as FieldData "TimeValue" (ParaView shows it when the file is opened alone).
  void set_time(double t) {
    require_finite("time", t);
    time_ = t;
    has_time_ = true;
  }

  // ---------------------------------------------------------------- output
  /// The whole file as text.
  std::string to_string(encoding enc = encoding::binary_appended) const {
    require_points("write");
    for (const auto& a : cell_data_)
      if (a.tuples != number_of_cells())
        throw invalid_parameter("hfdem: cell array '" + a.name + "' has " + std::to_string(a.tuples) +
                                " tuples for " + std::to_string(number_of_cells()) +
                                " cells (verts + lines + polys)");
    emitter em{enc, {}, {}};
    std::string& x = em.xml;
    x += "<?xml version=\"1.0\"?>\n";
    x += "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n";
    x += "  <PolyData>\n";
    if (has_time_) {
      x += "    <FieldData>\n";
      const double t[1] = {time_};
      auto a = detail::make_vtk_array("TimeValue", std::span<const double>(t), 1);
      em.array(a, "      ", true);
      x += "    </FieldData>\n";
    }
    x += "    <Piece NumberOfPoints=\"" + std::to_string(npoints_) + "\" NumberOfVerts=\"" +
         std::to_string(verts_.size()) + "\" NumberOfLines=\"" + std::to_string(lines_.size()) +
         "\" NumberOfStrips=\"0\" NumberOfPolys=\"" + std::to_string(polys_.size()) + "\">\n";
    x += "      <PointData>\n";
    for (const auto& a : point_data_) em.array(a, "        ");
    x += "      </PointData>\n      <CellData>\n";
    for (const auto& a : cell_data_) em.array(a, "        ");
    x += "      </CellData>\n      <Points>\n";
    em.array(detail::make_vtk_array("Points", std::span<const double>(points_), 3), "        ");
    x += "      </Points>\n";
    auto cells = [&](const char* tag, const detail::vtk_cells& c) {
      if (c.size() == 0) return;
      x += std::string("      <") + tag + ">\n";
      em.array(detail::make_vtk_array("connectivity", std::span<const std::int64_t>(c.connectivity), 1),
               "        ");
      em.array(detail::make_vtk_array("offsets", std::span<const std::int64_t>(c.offsets), 1), "        ");
      x += std::string("      </") + tag + ">\n";
    };
    cells("Verts", verts_);
    cells("Lines", lines_);
    cells("Polys", polys_);
    x += "    </Piece>\n  </PolyData>\n";
    if (enc == encoding::binary_appended) {
      x += "  <AppendedData encoding=\"base64\">\n   _";
      x += em.appended;
      x += "\n  </AppendedData>\n";
    }
    x += "</VTKFile>\n";
    return x;
  }

  /// Writes the .vtp file atomically (temp file + rename: ParaView never reads half a file).
  void write(const std::string& path, encoding enc = encoding::binary_appended) const {
    write_file_atomic(path, to_string(enc), atomic_options{.fsync = false});
  }

 private:
  static_assert(std::endian::native == std::endian::little, "hfdem: the VTK writer assumes a little-endian host");

  struct emitter {
    encoding enc;
    std::string xml, appended;
    void array(const detail::vtk_array& a, const char* indent, bool field = false) {
      xml += indent;
      xml += "<DataArray type=\"" + a.type + "\" Name=\"" + detail::xml_escape(a.name) + "\"";
      if (field) xml += " NumberOfTuples=\"" + std::to_string(a.tuples) + "\"";
      else xml += " NumberOfComponents=\"" + std::to_string(a.components) + "\"";
      if (enc == encoding::ascii) {
        xml += " format=\"ascii\">\n";
        xml += indent;
        xml += "  ";
        std::string body;
        a.append_ascii(body, a.bytes.data(), a.tuples * static_cast<std::size_t>(a.components));
        for (char c : body) {
          xml += c;
          if (c == '\n') { xml += indent; xml += "  "; }
        }
        xml += "\n";
        xml += indent;
        xml += "</DataArray>\n";
      } else {
        xml += " format=\"appended\" offset=\"" + std::to_string(appended.size()) + "\"/>\n";
        const std::uint64_t nbytes = a.bytes.size();
        unsigned char head[8];
        std::memcpy(head, &nbytes, 8);
        detail::base64_append(appended, head, 8);  // header and data are encoded separately
        detail::base64_append(appended, a.bytes.data(), a.bytes.size());
      }
    }
  };

  [[noreturn]] static void throw_size(const char* name, std::size_t got, std::size_t want) {
    throw invalid_parameter("hfdem: parameter '" + std::string(name) + "' has " + std::to_string(got) +
                            " values, expected " + std::to_string(want));
  }
  void require_points(const char* what) const {
    if (!points_set_)
      throw invalid_parameter(std::string("hfdem: vtk_polydata::") + what +
                              " needs the points first (parameter 'points' not set)");
  }
  template <class I, class J>
  detail::vtk_cells make_cells(const char* what, std::span<const I> offsets, std::span<const J> conn) const {
    require_points(what);
    detail::vtk_cells c;
    c.offsets.reserve(offsets.size());
    c.connectivity.reserve(conn.size());
    std::int64_t prev = 0;
    for (std::size_t i = 0; i < offsets.size(); ++i) {
      const auto o = static_cast<std::int64_t>(offsets[i]);
      if (o <= prev)
        throw invalid_parameter(std::string("hfdem: ") + what + " offsets must increase strictly from > 0 (offsets[" +
                                std::to_string(i) + "] = " + std::to_string(o) + ")");
      prev = o;
      c.offsets.push_back(o);
    }
    if (static_cast<std::size_t>(prev) != conn.size())
      throw invalid_parameter(std::string("hfdem: ") + what + " last offset " + std::to_string(prev) +
                              " differs from the connectivity size " + std::to_string(conn.size()));
    for (std::size_t i = 0; i < conn.size(); ++i) {
      const auto v = static_cast<std::int64_t>(conn[i]);
      if (v < 0 || static_cast<std::size_t>(v) >= npoints_)
        throw invalid_parameter(std::string("hfdem: ") + what + " connectivity[" + std::to_string(i) + "] = " +
                                std::to_string(v) + " is outside [0, " + std::to_string(npoints_) + ")");
      c.connectivity.push_back(v);
    }
    return c;
  }
  static void check_array(const std::string& name, std::size_t size, int ncomp, std::size_t tuples,
                          const std::vector<detail::vtk_array>& existing, const char* of) {
    if (name.empty()) throw invalid_parameter("hfdem: parameter 'name' of a VTK array is empty");
    if (ncomp < 1 || ncomp > 9) throw_invalid("ncomp", ncomp, "[1, 9]");
    for (const auto& a : existing)
      if (a.name == name) throw invalid_parameter("hfdem: parameter 'name': VTK array '" + name + "' added twice");
    if (size % static_cast<std::size_t>(ncomp) != 0)
      throw invalid_parameter("hfdem: VTK array '" + name + "' has " + std::to_string(size) +
                              " values, not a multiple of ncomp = " + std::to_string(ncomp));
    if (tuples != std::size_t(-1) && size / static_cast<std::size_t>(ncomp) != tuples)
      throw invalid_parameter("hfdem: VTK array '" + name + "' has " + std::to_string(size / ncomp) +
                              " tuples for " + std::to_string(tuples) + " " + of);
  }
  template <class S, int R>
  static std::vector<double> pad3(std::span<const Eigen::Matrix<S, R, 1>> v) {
    std::vector<double> flat(3 * v.size(), 0.0);
    for (std::size_t i = 0; i < v.size(); ++i)
      for (int k = 0; k < R; ++k) flat[3 * i + k] = static_cast<double>(v[i][k]);
    return flat;
  }

  std::vector<double> points_;
  std::size_t npoints_ = 0;
  bool points_set_ = false;
  detail::vtk_cells verts_, lines_, polys_;
  std::vector<detail::vtk_array> point_data_, cell_data_;
  double time_ = 0.0;
  bool has_time_ = false;
};

}  // namespace hfdem::io
