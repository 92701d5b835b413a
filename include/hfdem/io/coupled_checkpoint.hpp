// SPDX-License-Identifier: MIT
/// \file Checkpoint / restart of a coupled run (issue 3 item 5): the simulation<M>
/// (io/checkpoint.hpp, "sim.*" sections), the coupled_flow ("flow.*", coupled_flow::save) and
/// the caller's cursors (output files, loop counters, RNG: any other section names) in one
/// versioned, checksummed file written atomically with the previous one kept as `.prev`.
///
///   io::save_run_checkpoint(path, sim, flow, [&](io::archive_writer& w) { w.put_scalar("run.k", k); });
///
/// Restart, either
///  * build the run as at its start (same discs, same coupling arguments), then
///    `io::load_run_checkpoint(path, sim, flow, extra)`: the checkpoint overwrites what the
///    set-up and the coupling's constructor did to the simulation; or
///  * on an empty simulation: `auto flow = io::restore_run<flow_t>(path, sim, extra)`, which
///    restores the simulation and constructs the coupling in restore mode.
/// Either way the continued run is bit-identical to an uninterrupted one. A truncated,
/// corrupt or wrong-version file is refused with a checkpoint_error naming file and reason.
#pragma once
#include <hfdem/io/binary_archive.hpp>
#include <hfdem/io/checkpoint.hpp>

#include <memory>
#include <string>
#include <utility>

namespace hfdem::io {

/// Writes sim, flow and the caller's sections (`extra(archive_writer&)`; names must not
/// start with "sim." or "flow.") to `path` atomically, keeping `path.prev`.
template <class Sim, class Flow, class Extra>
void save_run_checkpoint(const std::string& path, Sim& sim, const Flow& flow, Extra&& extra) {
  save_checkpoint(path, sim, [&](archive_writer& w) {
    flow.save(w);
    extra(w);
  });
}
template <class Sim, class Flow>
void save_run_checkpoint(const std::string& path, Sim& sim, const Flow& flow) {
  save_run_checkpoint(path, sim, flow, [](archive_writer&) {});
}

/// Restores sim and an existing flow (constructed on `sim` before this call) from `path`;
/// `extra(const archive_reader&)` reads the caller's sections.
template <class Sim, class Flow, class Extra>
void load_run_checkpoint(const std::string& path, Sim& sim, Flow& flow, Extra&& extra) {
  load_checkpoint(path, sim, [&](const archive_reader& r) {
    flow.load(r);
    extra(r);
  });
}
template <class Sim, class Flow>
void load_run_checkpoint(const std::string& path, Sim& sim, Flow& flow) {
  load_run_checkpoint(path, sim, flow, [](const archive_reader&) {});
}

/// Restores sim from `path` and returns the coupling built in restore mode on it
/// (`Flow(sim, reader, solver_params...)`); `extra` reads the caller's sections.
template <class Flow, class Sim, class Extra, class... SolverParams>
std::unique_ptr<Flow> restore_run(const std::string& path, Sim& sim, Extra&& extra, const SolverParams&... sp) {
  std::unique_ptr<Flow> flow;
  load_checkpoint(path, sim, [&](const archive_reader& r) {
    flow = std::make_unique<Flow>(sim, r, sp...);
    extra(r);
  });
  return flow;
}

}  // namespace hfdem::io
