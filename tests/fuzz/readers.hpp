// SPDX-License-Identifier: MIT
// The input readers under fuzzing (issue 23 item 6): one entry per reader kind, fed raw bytes.
// A reader must accept the input or refuse it with its named error (invalid_parameter for the
// TOML files, io::checkpoint_error / io_error for checkpoints); any other exception, or a
// crash, is a defect: fuzz_one returns false for another exception and the caller aborts.
#pragma once
#include <hfdem/io/binary_archive.hpp>
#include <hfdem/boundary/wall.hpp>
#include <hfdem/core/random.hpp>
#include <hfdem/io/checkpoint.hpp>
#include <hfdem/model/simulation.hpp>

#include "filling_file.hpp"
#include "parameter_toml.hpp"
#include "scenario_file.hpp"
#include "sweep/run_table.hpp"

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <string_view>
#include <vector>

namespace hfdem_fuzz {

enum class reader { toml, checkpoint, table };

/// Every TOML reader of the examples on one text: targets.toml, material.toml, aperture.toml
/// (parameter_toml.hpp), filling files (filling_file.hpp) and scenario files (scenario_file.hpp).
inline bool toml_readers(std::string_view text) {
  try {
    const auto f = example_params::parse_parameter_file(text, "fuzz.toml");
    try { (void)example_params::targets_from(f); } catch (const hfdem::invalid_parameter&) {}
    try { (void)example_params::material_from(f); } catch (const hfdem::invalid_parameter&) {}
    try { (void)example_params::aperture_from(f); } catch (const hfdem::invalid_parameter&) {}
  } catch (const hfdem::invalid_parameter&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz: TOML reader threw an unnamed error: %s\n", e.what());
    return false;
  }
  try {
    (void)hfdem::examples::parse_filling(text, "fuzz.toml");
  } catch (const hfdem::invalid_parameter&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz: filling reader threw an unnamed error: %s\n", e.what());
    return false;
  }
  try {
    (void)hfdem::examples::parse_scenario(text, "fuzz.toml");
  } catch (const hfdem::invalid_parameter&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz: scenario reader threw an unnamed error: %s\n", e.what());
    return false;
  }
  return true;
}

/// The checkpoint reader (io::archive_reader) on the bytes written to `scratch`, then every
/// section read as the types the library reads.
inline bool checkpoint_reader(const std::uint8_t* data, std::size_t size, const std::string& scratch) {
  {
    std::ofstream out(scratch, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
  }
  try {
    const hfdem::io::archive_reader r(scratch, hfdem::io::checkpoint_version);
    for (const auto& n : r.names()) {
      try { (void)r.get_string(n); } catch (const hfdem::io::checkpoint_error&) {}
      try { (void)r.get<double>(n); } catch (const hfdem::io::checkpoint_error&) {}
      try { (void)r.get<std::uint64_t>(n); } catch (const hfdem::io::checkpoint_error&) {}
      try { (void)r.get_scalar<std::uint32_t>(n); } catch (const hfdem::io::checkpoint_error&) {}
    }
    static constexpr std::string_view cursor[] = {"flow_steps", "started", "stop", "dt", "volumes"};
    try { r.expect_fields("hf.cursor", cursor, "fuzz: "); } catch (const hfdem::io::checkpoint_error&) {}
  } catch (const hfdem::io::io_error&) {  // checkpoint_error derives from it
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz: checkpoint reader threw an unnamed error: %s\n", e.what());
    return false;
  }
  return true;
}

/// The sweep's run-table readers (examples/sweep/run_table.hpp) on the bytes written to
/// `scratch`.csv and `scratch`.toml: each must return a table (its defects listed) or throw
/// invalid_parameter (an unreadable file: io_error).
inline bool table_readers(const std::uint8_t* data, std::size_t size, const std::string& scratch) {
  for (const char* ext : {".csv", ".toml"}) {
    const std::string path = scratch + ext;
    {
      std::ofstream out(path, std::ios::binary | std::ios::trunc);
      out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
    }
    try {
      sweep::table_defects bad;
      const auto t = sweep::read_table(path, bad);
      if (bad.empty() && t.rows.empty()) {  // a table without defects has runs
        std::fprintf(stderr, "fuzz: table reader accepted a table without runs\n");
        return false;
      }
    } catch (const hfdem::invalid_parameter&) {
    } catch (const hfdem::io::io_error&) {
    } catch (const std::exception& e) {
      std::fprintf(stderr, "fuzz: table reader threw an unnamed error: %s\n", e.what());
      return false;
    }
  }
  return true;
}

inline bool fuzz_one(reader k, const std::uint8_t* data, std::size_t size, const std::string& scratch) {
  if (k == reader::toml) return toml_readers(std::string_view(reinterpret_cast<const char*>(data), size));
  if (k == reader::table) return table_readers(data, size, scratch);
  return checkpoint_reader(data, size, scratch);
}

/// A small real checkpoint (the seed of the checkpoint corpus, corpus/checkpoint/seed.hfdem,
/// written by `fuzz_replay --write-checkpoint-seed`): io::save_checkpoint of a two-disc bonded
/// simulation of the default model (its "sim.*" sections and model tag), with named-field groups
/// as the hydraulic-fracture experiment writes them ("hf.geometry.*", "hf.cursor.*") and a run's
/// text sections. Written to `path` (and `path`.prev), returned as bytes.
inline std::vector<unsigned char> seed_checkpoint(const std::string& path) {
  hfdem::simulation<hfdem::default_policies<hfdem::dim2, double>> sim;
  sim.settings.contact.contact = {.emod = 1e9, .kratio = 1.5, .fric = 0.5};
  sim.settings.contact.bond = {.pb_emod = 1e9, .pb_kratio = 1.5, .pb_ten = 5e6, .pb_coh = 10e6, .pb_fa = 30};
  sim.particles.add({0.0, 0.0}, 1e-3, 2650);
  sim.particles.add({2e-3, 0.0}, 1e-3, 2650);
  sim.add_wall(hfdem::boundary::segment<double>({-2e-3, -1e-3}, {4e-3, -1e-3}, "bottom"));
  hfdem::rng g(1);
  sim.install_bonds(g, 1e-5);
  sim.run(3);
  hfdem::io::save_checkpoint(path, sim, [](hfdem::io::archive_writer& w) {
    w.put_string("run.example", "hydraulic_fracture");
    w.put_string("run.options", "vtk_every=25");
    w.put_scalar("run.csv_bytes", std::uint64_t(1234));
    w.put_scalar("hf.version", std::uint32_t(6));
    for (const char* f : {"centre_x", "centre_y", "wellbore_radius", "r_max", "notch_angle", "notch_length",
                          "wellbore_volume", "dt_ramp", "reached_time"})
      w.put_scalar(std::string("hf.geometry.") + f, 1.5e-3);
    w.put_scalar("hf.cursor.flow_steps", std::uint64_t(8));
    w.put_scalar("hf.cursor.started", std::uint8_t(1));
    w.put_scalar("hf.cursor.stop", std::uint8_t(0));
    w.put_scalar("hf.cursor.dt", 2.5e-4);
    w.put("hf.cursor.volumes", std::vector<double>{1e-9, 2e-9, 3e-9});
  });
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace hfdem_fuzz
