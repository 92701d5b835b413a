// SPDX-License-Identifier: MIT
/// \file Shared pieces of the two SPEC §3 (R2) flow-validation examples: the command line
/// (--out DIR, --scheme explicit|implicit, --quiet, --checkpoint-every N[s], --restart FILE,
/// --overwrite; errors exit with status 2, common/exit_codes.hpp),
/// checkpoint / restart helpers (io/coupled_checkpoint.hpp, checkpointing.hpp), the output
/// folder of a run with its run key and restart checks (output_folder.hpp), a rigid square
/// disc packing as a simulation, the step-time schedule for the implicit solver, error norms,
/// the domain VTK file and the profile pictures (tools/flow_profiles.py).
#pragma once
#include <CLI/CLI.hpp>

#include <hfdem/flow/coupling.hpp>
#include <hfdem/io/coupled_checkpoint.hpp>
#include <hfdem/io/csv.hpp>
#include <hfdem/io/pictures.hpp>
#include <hfdem/io/flow_output.hpp>
#include <hfdem/io/vtk.hpp>
#include <hfdem/model/simulation.hpp>

#include "checkpointing.hpp"
#include "json_output.hpp"
#include "output_folder.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace flow_validation {

using v2 = hfdem::vec<hfdem::dim2, double>;

/// Rigid discs: no mechanical step is run (flow_only schedule), the model only stores them.
struct rigid_model : hfdem::default_policies<hfdem::dim2, double> {
  using damping = hfdem::integrate::no_damping;
  using timestep = hfdem::integrate::fixed_timestep;
};
using sim_t = hfdem::simulation<rigid_model>;

struct options {
  std::string out = "flow_out";
  std::string scheme = "implicit";
  bool quiet = false;
  bool overwrite = false;                ///< --overwrite: clear a non-empty DIR first (common/output_folder.hpp)
  example_checkpoint::every checkpoint;  ///< --checkpoint-every N (flow steps) or Ts (fluid seconds)
  std::string restart;                  ///< --restart FILE: continue from this checkpoint
  std::string run_text;                 ///< the options that change the results (run_options_text), set by the example
};

/// The options text of a run: the scheme and the example's own options that change the results
/// (`extra`, "name=value" words). It goes into every checkpoint (run.options) and, hashed, into
/// the folder's run key, so a restart with other options, or into another run's --out, is
/// refused naming what differs (io/option_diff.hpp, output_folder.hpp).
inline std::string run_options_text(const options& o, const std::string& extra = {}) {
  return "scheme=" + o.scheme + (extra.empty() ? "" : " " + extra);
}
/// "%.17g": an options value that round-trips.
inline std::string option_number(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", x);
  return b;
}

/// The checkpoint of a run: DIR/checkpoint.hfdem (the previous one kept as .prev).
inline std::string checkpoint_path(const options& o) { return o.out + "/checkpoint.hfdem"; }

/// Parses the command line (CLI11); `extra` adds the example's own options to the app.
/// Prints the usage and exits 0 for --help; prints CLI11's message and exits 2 on a bad option.
inline options parse(int argc, char** argv, const char* name,
                     const std::function<void(CLI::App&)>& extra = {}) {
  options o;
  CLI::App app{std::string(name) + ": SPEC §3 (R2) flow validation against the analytical solution"};
  app.footer("checkpoints: DIR/checkpoint.hfdem, the previous one kept as .prev; exit status, the lock of DIR\n"
             "and --overwrite: docs/failure.md\n");
  app.add_option("--out", o.out, "output directory");
  app.add_option("--scheme", o.scheme, "flow solver (default implicit)")->check(CLI::IsMember({"explicit", "implicit"}));
  app.add_flag("--quiet", o.quiet, "no progress lines");
  app.add_option("--restart", o.restart, "continue from this checkpoint");
  app.add_flag("--overwrite", o.overwrite, "clear the outputs of an earlier run in --out first");
  app.add_option_function<std::string>(
      "--checkpoint-every",
      [&](const std::string& v) {
        try {
          o.checkpoint = example_checkpoint::parse_every(v);
        } catch (const std::invalid_argument& e) {
          throw CLI::ValidationError("--checkpoint-every", e.what());
        }
      },
      "N (flow steps) or Ts (simulated seconds) between checkpoints");
  if (extra) extra(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);  // prints the usage (--help) or the error
    std::exit(rc == 0 ? 0 : 2);
  }
  return o;
}

using example_checkpoint::checkpoint_schedule;
using example_checkpoint::csv_bytes;
using example_checkpoint::series_csv;

/// Pressure snapshots <-> one flat checkpoint section (rows of equal length).
inline void put_snapshots(hfdem::io::archive_writer& w, const std::string& name,
                          const std::vector<std::vector<double>>& snap) {
  std::vector<double> flat;
  for (const auto& s : snap) flat.insert(flat.end(), s.begin(), s.end());
  w.put(name, flat);
  w.put_scalar(name + ".rows", std::uint64_t(snap.size()));
}
inline std::vector<std::vector<double>> get_snapshots(const hfdem::io::archive_reader& r, const std::string& name) {
  const auto flat = r.get<double>(name);
  const auto rows = r.get_scalar<std::uint64_t>(name + ".rows");
  if (rows == 0) return {};
  if (flat.size() % rows != 0) throw hfdem::io::checkpoint_error("hfdem: checkpoint '" + r.path() + "': bad '" + name + "'");
  const std::size_t m = flat.size() / rows;
  std::vector<std::vector<double>> snap;
  for (std::size_t k = 0; k < rows; ++k) snap.emplace_back(flat.begin() + long(k * m), flat.begin() + long((k + 1) * m));
  return snap;
}

/// Refuses a checkpoint of another example, or one written with other options (o.run_text),
/// naming each option that differs with both values (checkpointing.hpp check_run).
inline void check_run(const hfdem::io::archive_reader& r, const std::string& example, const options& o) {
  example_checkpoint::check_run(r, example, o.run_text);
}
inline void put_run(hfdem::io::archive_writer& w, const std::string& example, const options& o) {
  example_checkpoint::put_run(w, example, o.run_text);
}

/// Runs `body` (returning the exit code) inside the output folder o.out of `example`
/// (output_folder.hpp): the folder's lock, the fresh/overwrite rule and the run key of
/// `example` + o.run_text; a restart is first checked against its checkpoint (damage, example,
/// options) and then against the folder's key, so a restart into another run's folder is
/// refused before anything in it changes. summary.json is committed after `body` returned.
/// The folder is neither copyable nor movable, so it lives here, around the call.
template <class Body>
int run_in_output_folder(const options& o, const std::string& example, Body&& body) {
  const std::string key = example_output::output_folder::run_key(example + " " + o.run_text);
  const example_output::output_folder folder(o.out, example,
                                             {.overwrite = o.overwrite, .restart = !o.restart.empty(), .run_key = key});
  if (!o.restart.empty()) {
    check_run(hfdem::io::archive_reader(o.restart, hfdem::io::checkpoint_version), example, o);
    folder.require_run_key(key);
  }
  const int rc = body();
  folder.commit_summary();
  return rc;
}

/// Adds one fixed disc; contacts are found by the simulation's search.
inline void add_disc(sim_t& sim, const v2& x, double r) {
  const std::size_t i = sim.particles.add(x, r, 2650.0);
  sim.particles.fixity[i] = hfdem::fix_all;
}

/// A simulation holding nothing yet, with contact parameters that validate (never stepped).
inline void configure(sim_t& sim, double R) {
  sim.settings.contact.contact = {.emod = 1e9, .kratio = 1.0, .fric = 0.5};
  sim.settings.contact.bond = {.pb_emod = 1e9, .pb_kratio = 1.0, .pb_ten = 1e6, .pb_coh = 1e6, .pb_fa = 30};
  sim.settings.contact_margin = 1e-6 * R;  // touching lattice neighbours are candidates
}

/// Implicit (backward Euler) step: dt_0 while t < dt_0 / ratio, then ratio * t (geometric
/// growth), never above dt_max; the caller shortens it to land on output times.
inline double implicit_step(double t, double dt0, double ratio, double dt_max) {
  return std::min(dt_max, std::max(dt0, ratio * t));
}

struct norms {
  double rms = 0, max = 0;
};
inline norms error_norms(const std::vector<double>& a, const std::vector<double>& b) {
  norms n;
  for (std::size_t k = 0; k < a.size(); ++k) {
    const double e = a[k] - b[k];
    n.rms += e * e;
    n.max = std::max(n.max, std::abs(e));
  }
  n.rms = a.empty() ? 0.0 : std::sqrt(n.rms / double(a.size()));
  return n;
}

/// The domains (pressure, areas, flags) and the pipes (aperture, flow rate) as VTK layers.
template <class Coupling>
void write_domains_vtp(const std::string& path, const sim_t& sim, const Coupling& cf) {
  hfdem::io::domains_polydata(sim, cf).write(path);
  std::string pipes = path;
  const auto dot = pipes.rfind("domains");
  pipes = dot == std::string::npos ? path + ".pipes.vtp" : pipes.replace(dot, 7, "pipes");
  hfdem::io::pipes_polydata(sim, cf).write(pipes);
}

/// P_D profiles picture: tools/flow_profiles.py SUMMARY --out PNG.
inline bool profiles_picture(const std::string& summary, const std::string& png, const std::string& xlabel,
                             bool quiet) {
  hfdem::io::picture_options po;
  po.quiet = quiet;
#ifdef HFDEM_SOURCE_DIR
  po.script = std::string(HFDEM_SOURCE_DIR) + "/tools/flow_profiles.py";
#else
  po.script = "tools/flow_profiles.py";
#endif
  return hfdem::io::make_picture({summary, "--x", xlabel, "--out", png}, po);
}

}  // namespace flow_validation
