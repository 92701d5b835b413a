// SPDX-License-Identifier: MIT
// Filling files (docs/lap_shear.md): the smooth-joint parameters of a natural-fracture filling
// fitted by `lap_shear --fit`, in TOML, read and written with toml++. The fitted files live in
// examples/lap_shear/fillings/<name>.toml; the natural-fracture runs read them by name:
//
//   const hfdem::lab::filling f = hfdem::examples::load_filling("cement");
//   auto joint = f.joint_in(matrix, r_min, ratio);   // the filling in a matrix (MODEL.md §4.4)
//
// Layout (every key required, nothing else allowed; numbers are TOML floats, written in
// shortest round-trip form so a file reads back bit-identical):
//
//   name = "cement"                       # a SPEC.md §5 filling
//   [smooth_joint]                        # contact::smooth_joint params (PFC names, SI units)
//   sj_kn = ..., sj_ks = ...              # [Pa/m] stiffness used by the lap-shear twin
//   sj_ten = ..., sj_coh = ...            # [Pa] bond strengths (fitted)
//   sj_fa = ..., sj_fric = ..., sj_da = ..., sj_rmul = ...   # [deg], [-], [deg], [-]
//   sj_bonded = true
//   [lap_shear]                           # the fit's record
//   target_MPa = ..., shear_strength_MPa = ... (mean over the seeds), relative_error = ...,
//   seed = N (integer, the first packing seed), per_seed_MPa = [...] (tau of seeds N, N + 1, ...)
//
// Every defect is an hfdem::invalid_parameter naming the file and the key: a missing key, an
// unknown key, a value of the wrong type, an out-of-range value, a file whose name differs.
#pragma once
#include <hfdem/core/error.hpp>
#include <hfdem/lab/filling.hpp>

#include "toml_config.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <string_view>

namespace hfdem::examples {

namespace detail {

[[noreturn]] inline void filling_error(const std::string& file, const std::string& key, const std::string& what) {
  throw invalid_parameter("hfdem: filling file '" + file + "': parameter '" + key + "' " + what);
}

/// Every key of `t` is in `allowed` (prefix "table." for messages).
inline void only_keys(const toml::table& t, const std::set<std::string>& allowed, const std::string& file,
                      const std::string& prefix) {
  for (const auto& [k, v] : t) {
    (void)v;
    const std::string key(k.str());
    if (!allowed.count(key)) filling_error(file, prefix + key, "is not a known key");
  }
}

inline const toml::node& need(const toml::table& t, const std::string& key, const std::string& file,
                              const std::string& prefix) {
  const toml::node* n = t.get(key);
  if (!n) filling_error(file, prefix + key, "is missing");
  return *n;
}

inline double need_float(const toml::table& t, const std::string& key, const std::string& file,
                         const std::string& prefix) {
  const auto& n = need(t, key, file, prefix);
  if (!n.is_floating_point())
    filling_error(file, prefix + key, std::string("must be a float, not a ") + (n.is_integer() ? "integer" : n.is_string() ? "string" : n.is_boolean() ? "boolean" : "table or array"));
  return n.as_floating_point()->get();
}

inline const toml::table& need_table(const toml::table& t, const std::string& key, const std::string& file) {
  const auto& n = need(t, key, file, "");
  if (!n.is_table()) filling_error(file, key, "must be a table");
  return *n.as_table();
}

}  // namespace detail

/// Directory of the fitted filling files: $HFDEM_FILLINGS if set, else the source tree's
/// examples/lap_shear/fillings.
inline std::filesystem::path default_fillings_dir() {
  if (const char* e = std::getenv("HFDEM_FILLINGS"); e && *e) return e;
#ifdef HFDEM_SOURCE_DIR
  return std::filesystem::path(HFDEM_SOURCE_DIR) / "examples" / "lap_shear" / "fillings";
#else
  return "examples/lap_shear/fillings";
#endif
}

/// \brief Parses filling-file text (`file` names it in messages); strict (file comment).
inline lab::filling parse_filling(std::string_view text, const std::string& file = "<text>") {
  toml::table doc;
  example_toml::require_ascii(text, "filling file '" + file + "'");  // toml++ 3.3.0 UB (toml_ascii.hpp)
  try {
    doc = toml::parse(text, file);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << "hfdem: filling file '" << file << "' line " << e.source().begin.line << ": " << e.description();
    throw invalid_parameter(os.str());
  }
  using detail::need_float;
  detail::only_keys(doc, {"name", "smooth_joint", "lap_shear"}, file, "");
  lab::filling f;
  const auto& nm = detail::need(doc, "name", file, "");
  if (!nm.is_string()) detail::filling_error(file, "name", "must be a string");
  f.name = nm.as_string()->get();
  try {
    (void)lab::filling_by_name(f.name);
  } catch (const invalid_parameter&) {
    detail::filling_error(file, "name", std::string("= '") + f.name + "' is not a known filling; valid names: " +
                                           lab::filling_names());
  }

  const std::string sj = "smooth_joint.";
  const auto& j = detail::need_table(doc, "smooth_joint", file);
  detail::only_keys(j, {"sj_kn", "sj_ks", "sj_ten", "sj_coh", "sj_fa", "sj_fric", "sj_da", "sj_rmul", "sj_bonded"}, file,
                    sj);
  auto& p = f.joint;
  p.sj_kn = need_float(j, "sj_kn", file, sj);
  p.sj_ks = need_float(j, "sj_ks", file, sj);
  p.sj_ten = need_float(j, "sj_ten", file, sj);
  p.sj_coh = need_float(j, "sj_coh", file, sj);
  p.sj_fa = need_float(j, "sj_fa", file, sj);
  p.sj_fric = need_float(j, "sj_fric", file, sj);
  p.sj_da = need_float(j, "sj_da", file, sj);
  p.sj_rmul = need_float(j, "sj_rmul", file, sj);
  const auto& b = detail::need(j, "sj_bonded", file, sj);
  if (!b.is_boolean()) detail::filling_error(file, sj + "sj_bonded", "must be a boolean (true or false)");
  p.sj_bonded = b.as_boolean()->get();

  const std::string ls = "lap_shear.";
  const auto& l = detail::need_table(doc, "lap_shear", file);
  detail::only_keys(l, {"target_MPa", "shear_strength_MPa", "relative_error", "seed", "per_seed_MPa"}, file, ls);
  f.target = need_float(l, "target_MPa", file, ls) * 1e6;
  f.shear_strength = need_float(l, "shear_strength_MPa", file, ls) * 1e6;
  f.relative_error = need_float(l, "relative_error", file, ls);
  const auto& sd = detail::need(l, "seed", file, ls);
  if (!sd.is_integer() || sd.as_integer()->get() < 0)
    detail::filling_error(file, ls + "seed", "must be a non-negative integer");
  f.seed = std::uint64_t(sd.as_integer()->get());
  const auto& ps = detail::need(l, "per_seed_MPa", file, ls);
  if (!ps.is_array()) detail::filling_error(file, ls + "per_seed_MPa", "must be an array of floats");
  for (const auto& e : *ps.as_array()) {
    if (!e.is_floating_point()) detail::filling_error(file, ls + "per_seed_MPa", "must be an array of floats");
    f.per_seed.push_back(e.as_floating_point()->get() * 1e6);
  }
  try {
    f.validate();
  } catch (const invalid_parameter& e) {
    throw invalid_parameter(std::string(e.what()) + " (in filling file '" + file + "')");
  }
  return f;
}

/// Reads a filling file (invalid_parameter when it cannot be read or is not valid).
inline lab::filling read_filling(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw invalid_parameter("hfdem: parameter 'filling file' = '" + path.string() + "' cannot be read");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_filling(ss.str(), path.string());
}

/// \brief The fitted filling called `name` (brown_glue, black_glue, cement, white_glue) from
/// `dir`/<name>.toml; the file's own name must match.
inline lab::filling load_filling(std::string_view name, const std::filesystem::path& dir = default_fillings_dir()) {
  (void)lab::filling_by_name(name);  // unknown name: named error listing the valid ones
  const auto path = dir / (std::string(name) + ".toml");
  lab::filling f = read_filling(path);
  if (f.name != name) detail::filling_error(path.string(), "name", "= '" + f.name + "' differs from the file name '" + std::string(name) + "'");
  return f;
}

/// Filling-file text of f (readable by parse_filling; numbers round-trip exactly). `comment`
/// lines go first as `#` lines.
inline std::string filling_toml(const lab::filling& f, std::string_view comment = {}) {
  f.validate();
  toml::table j{{"sj_kn", f.joint.sj_kn},     {"sj_ks", f.joint.sj_ks},     {"sj_ten", f.joint.sj_ten},
                {"sj_coh", f.joint.sj_coh},   {"sj_fa", f.joint.sj_fa},     {"sj_fric", f.joint.sj_fric},
                {"sj_da", f.joint.sj_da},     {"sj_rmul", f.joint.sj_rmul}, {"sj_bonded", f.joint.sj_bonded}};
  toml::table l{{"target_MPa", f.target / 1e6},
                {"shear_strength_MPa", f.shear_strength / 1e6},
                {"relative_error", f.relative_error},
                {"seed", std::int64_t(f.seed)}};
  toml::array per;
  for (double t : f.per_seed) per.push_back(t / 1e6);
  l.insert("per_seed_MPa", per);
  toml::table doc{{"name", f.name}, {"smooth_joint", j}, {"lap_shear", l}};
  return example_toml::toml_text(doc, comment);
}

/// Writes filling_toml(f, comment) to `path` (directories created).
inline void write_filling(const std::filesystem::path& path, const lab::filling& f, std::string_view comment = {}) {
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary);
  if (!out) throw invalid_parameter("hfdem: parameter 'filling file' = '" + path.string() + "' cannot be written");
  out << filling_toml(f, comment);
}

}  // namespace hfdem::examples
