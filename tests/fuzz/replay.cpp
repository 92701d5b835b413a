// SPDX-License-Identifier: MIT
// Deterministic replay of the fuzz corpus (issue 23 item 6), built with the normal compiler so
// CI runs it without clang: every file of tests/fuzz/corpus/<reader>/ (and, for checkpoints, the
// real checkpoint of readers.hpp seed_checkpoint(), written by this build) goes through its reader, then MUTATIONS deterministic mutations
// of each (byte flips, overwrites with boundary bytes, truncations, duplicated and deleted
// runs; a fixed-seed generator). Every input must be accepted or refused with the reader's
// named error (readers.hpp). Exit 0 when all were, 1 otherwise (a crash fails the test too).
// Corpus folders: toml/ (the examples' TOML files), checkpoint/, table/ (sweep run tables).
//
//   fuzz_replay CORPUS_DIR SCRATCH_DIR MUTATIONS
//   fuzz_replay --write-checkpoint-seed PATH      (writes the seed checkpoint: corpus/checkpoint/seed.hfdem)
#include "readers.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <vector>

namespace fs = std::filesystem;
using bytes = std::vector<std::uint8_t>;

namespace {
bytes mutate(const bytes& in, std::mt19937_64& g) {
  bytes b = in;
  const int edits = 1 + int(g() % 4);
  for (int e = 0; e < edits; ++e) {
    const std::size_t n = b.size();
    const std::size_t at = n ? g() % n : 0;
    switch (g() % 6) {
      case 0: if (n) b[at] ^= std::uint8_t(1u << (g() % 8)); break;
      case 1: {
        static const std::uint8_t edge[] = {0, 0xff, 0x7f, 0x80, '=', '[', ']', '"', '\n', '.', '-', 'e'};
        if (n) b[at] = edge[g() % sizeof edge];
        break;
      }
      case 2: b.resize(at); break;
      case 3: if (n) { const std::size_t len = std::min<std::size_t>(1 + g() % 16, n - at); b.insert(b.begin() + long(at), b.begin() + long(at), b.begin() + long(at + len)); } break;
      case 4: if (n) { const std::size_t len = std::min<std::size_t>(1 + g() % 16, n - at); b.erase(b.begin() + long(at), b.begin() + long(at + len)); } break;
      default: if (n >= 8) { const std::uint64_t v = g(); std::copy_n(reinterpret_cast<const std::uint8_t*>(&v), std::min<std::size_t>(8, n - at), b.begin() + long(at)); } break;
    }
  }
  return b;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc == 3 && std::string(argv[1]) == "--write-checkpoint-seed") {  // corpus/checkpoint/seed.hfdem
    (void)hfdem_fuzz::seed_checkpoint(argv[2]);
    std::filesystem::remove(std::string(argv[2]) + ".prev");
    return 0;
  }
  if (argc != 4) {
    std::fprintf(stderr, "usage: fuzz_replay CORPUS_DIR SCRATCH_DIR MUTATIONS\n");
    return 2;
  }
  const fs::path corpus = argv[1], scratch_dir = argv[2];
  const long mutations = std::strtol(argv[3], nullptr, 10);
  fs::create_directories(scratch_dir);
  const std::string scratch = (scratch_dir / "fuzz.hfdem").string();  // the table reader adds .csv / .toml
  std::mt19937_64 g(23);
  std::size_t inputs = 0, bad = 0;
  for (const auto& [dir, kind] : {std::pair{"toml", hfdem_fuzz::reader::toml}, std::pair{"checkpoint", hfdem_fuzz::reader::checkpoint},
                                  std::pair{"table", hfdem_fuzz::reader::table}}) {
    std::vector<bytes> seeds;
    std::vector<fs::path> files;
    if (fs::is_directory(corpus / dir))
      for (const auto& e : fs::directory_iterator(corpus / dir)) files.push_back(e.path());
    std::sort(files.begin(), files.end());  // a fixed order: the mutations are reproducible
    for (const auto& p : files) {
      std::ifstream in(p, std::ios::binary);
      seeds.emplace_back(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    if (kind == hfdem_fuzz::reader::checkpoint) {
      const auto s = hfdem_fuzz::seed_checkpoint((scratch_dir / "seed.hfdem").string());
      seeds.emplace_back(s.begin(), s.end());
    }
    // each input is kept in SCRATCH_DIR/last_input first: after a crash it is the one to look at
    const fs::path last = scratch_dir / "last_input";
    auto one = [&](const bytes& b) {
      std::ofstream(last, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(b.data()), std::streamsize(b.size()));
      ++inputs;
      if (!hfdem_fuzz::fuzz_one(kind, b.data(), b.size(), scratch)) ++bad;
    };
    for (const auto& s : seeds) {
      one(s);
      for (long m = 0; m < mutations; ++m) one(mutate(s, g));
    }
    std::printf("fuzz_replay: %s: %zu seeds\n", dir, seeds.size());
  }
  {  // a grid whose product passes sweep::max_table_runs is refused before the product is made
    const fs::path big = scratch_dir / "grid_too_many.toml";
    std::ofstream(big) << "[grid]\nb_cm = [1, 2, 3, 4]\nl_cm = [1, 2, 3, 4]\nalpha_deg = [1, 2, 3, 4]\n"
                          "sigma_h_MPa = [1, 2, 3, 4]\nKn_md = [1, 2, 3, 4]\nsigma_H_MPa = [1, 2, 3, 4]\n"
                          "side_cm = [10, 20, 30, 40]\nseed = [1, 2, 3, 4]\nt_max_s = [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16]\n";
    sweep::table_defects defects;
    const auto t = sweep::read_table(big.string(), defects);
    const bool refused = t.rows.empty() && defects.size() == 1 && defects[0].find("more than 999999 runs") != std::string::npos;
    std::printf("fuzz_replay: a grid of 4^8 x 16 runs %s\n", refused ? "refused" : "NOT refused");
    if (!refused) ++bad;
  }
  std::printf("fuzz_replay: %zu inputs, %zu refused with an unnamed error\n", inputs, bad);
  return bad ? 1 : 0;
}
