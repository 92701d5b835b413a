// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include <hfdem/core/scalar.hpp>
#include <hfdem/io/binary_archive.hpp>

#include "io_test_util.hpp"

#include <bit>
#include <cstdint>
#include <stdexcept>

using hfdem::io::archive_reader;
using hfdem::io::archive_writer;
using hfdem::io::checkpoint_error;

namespace {
struct bond_state {  // a trivially copyable per-contact state, as the contact laws keep
  double fn, fs;
  std::int32_t intact;
  float damage;
};

archive_writer sample(double time) {
  archive_writer w(7);
  std::vector<hfdem::vec<hfdem::dim2>> pos = {{1.0, 2.0}, {-3.5, 4.25e-9}};
  std::vector<hfdem::vec<hfdem::dim3, float>> spin = {{1.f, 2.f, 3.f}};
  w.put("positions", pos);
  w.put("spin", spin);
  w.put("ids", std::vector<std::uint64_t>{5, 6, 1ull << 63});
  w.put("bonds", std::vector<bond_state>{{1.0, -2.0, 1, 0.5f}, {3.0, 4.0, 0, 1.0f}});
  w.put("empty", std::vector<double>{});
  w.put_scalar("time_s", time);
  w.put_scalar("step", std::int64_t(123456789));
  w.put_string("scenario", "[run]\nname = \"r3\"\0tail");
  return w;
}
}  // namespace

TEST_CASE("archive: sections round-trip bit-exact") {
  hfdem_test::scratch_dir d("ckp");
  const std::string path = d / "state.ckp";
  sample(0.1 + 0.2).write(path);
  archive_reader r(path, 7);
  CHECK(r.content_version() == 7);
  CHECK(r.names() == std::vector<std::string>{"positions", "spin", "ids", "bonds", "empty", "time_s", "step", "scenario"});
  const auto pos = r.get<hfdem::vec<hfdem::dim2>>("positions");
  REQUIRE(pos.size() == 2);
  CHECK(pos[1].x() == -3.5);
  CHECK(pos[1].y() == 4.25e-9);
  CHECK(r.get<hfdem::vec<hfdem::dim3, float>>("spin")[0].z() == 3.f);
  CHECK(r.get<std::uint64_t>("ids") == std::vector<std::uint64_t>{5, 6, 1ull << 63});
  const auto b = r.get<bond_state>("bonds");
  REQUIRE(b.size() == 2);
  CHECK(b[0].fs == -2.0);
  CHECK(b[1].intact == 0);
  CHECK(b[0].damage == 0.5f);
  CHECK(r.get<double>("empty").empty());
  CHECK(std::bit_cast<std::uint64_t>(r.get_scalar<double>("time_s")) == std::bit_cast<std::uint64_t>(0.1 + 0.2));
  CHECK(r.get_scalar<std::int64_t>("step") == 123456789);
  CHECK(r.get_string("scenario") == "[run]\nname = \"r3\"");
}

TEST_CASE("archive: missing sections and type mismatches are refused") {
  hfdem_test::scratch_dir d("ckp2");
  const std::string path = d / "state.ckp";
  sample(1.0).write(path);
  archive_reader r(path, 7);
  CHECK_THROWS_WITH_AS(r.get<double>("velocities"), doctest::Contains("no section 'velocities'"), checkpoint_error);
  CHECK_THROWS_WITH_AS(r.get<hfdem::vec<hfdem::dim3>>("positions"), doctest::Contains("requested 3 x float64"),
                       checkpoint_error);
  CHECK_THROWS_WITH_AS(r.get<float>("time_s"), doctest::Contains("section 'time_s'"), checkpoint_error);
  CHECK_THROWS_WITH_AS(r.get_scalar<std::uint64_t>("ids"), doctest::Contains("holds 3 values"), checkpoint_error);
  archive_writer w(1);
  w.put_scalar("a", 1.0);
  CHECK_THROWS_WITH_AS(w.put_scalar("a", 2.0), doctest::Contains("twice"), hfdem::invalid_parameter);
  CHECK_THROWS_WITH_AS(w.put_scalar("", 2.0), doctest::Contains("'name'"), hfdem::invalid_parameter);
}

TEST_CASE("archive: truncated, corrupt, foreign and wrong-version files are refused") {
  hfdem_test::scratch_dir d("ckp3");
  const std::string path = d / "state.ckp";
  sample(1.0).write(path);
  const std::string good = hfdem_test::slurp(path);
  auto refuse = [&](const std::string& bytes, const char* why, std::uint32_t version = 7) {
    const std::string p = d / "bad.ckp";
    hfdem_test::spit(p, bytes);
    CAPTURE(why);
    CHECK_THROWS_WITH_AS(archive_reader(p, version), doctest::Contains(why), checkpoint_error);
  };
  for (std::size_t cut : {std::size_t(0), std::size_t(5), std::size_t(20), good.size() / 2, good.size() - 1})
    refuse(good.substr(0, cut), "truncated");
  for (std::size_t at = 32; at < good.size(); at += 37) {  // one flipped bit anywhere after the header
    std::string bad = good;
    bad[at] = char(bad[at] ^ 0x10);
    refuse(bad, at + 8 < good.size() ? "checksum mismatch" : "checksum");
  }
  std::string foreign = good;
  foreign[0] = 'X';
  refuse(foreign, "wrong magic");
  std::string fmt = good;
  fmt[8] = 2;
  refuse(fmt, "container format version 2");
  refuse(good, "content version 7, this build reads version 8 (written by an older build", 8);
  refuse(good, "content version 7, this build reads version 6 (written by a newer build)", 6);
  refuse(good + "x", "corrupt");
  CHECK_THROWS_WITH_AS(archive_reader(d / "none.ckp", 7), doctest::Contains("none.ckp"), checkpoint_error);
  CHECK_NOTHROW(archive_reader(path, 7));
}

TEST_CASE("archive: a group of named fields is refused naming a missing or an extra field") {
  hfdem_test::scratch_dir d("ckp_fields");
  const std::string path = d / "fields.ckp";
  static constexpr std::string_view fields[] = {"x", "y", "z"};
  auto write = [&](std::initializer_list<const char*> names) {
    archive_writer w(7);
    for (const char* n : names) w.put_scalar(std::string("geo.") + n, 1.0);
    w.put_scalar("geometry", 2.0);  // another group whose name starts alike
    w.put_scalar("geo", 3.0);
    w.write(path);
    return archive_reader(path, 7);
  };
  CHECK_NOTHROW(write({"x", "y", "z"}).expect_fields("geo", fields));
  CHECK_THROWS_WITH_AS(write({"x", "z"}).expect_fields("geo", fields, "rig: "),
                       doctest::Contains("refused: rig: field 'y' of 'geo' is missing"), checkpoint_error);
  CHECK_THROWS_WITH_AS(write({"x", "y", "z", "w"}).expect_fields("geo", fields),
                       doctest::Contains("unknown field 'w' in 'geo'"), checkpoint_error);
}

TEST_CASE("archive: the previous checkpoint survives until the new one is complete") {
  hfdem_test::scratch_dir d("ckp4");
  const std::string path = d / "state.ckp";
  sample(1.0).write(path);
  sample(2.0).write(path);
  CHECK(archive_reader(path, 7).get_scalar<double>("time_s") == 2.0);
  CHECK(archive_reader(path + ".prev", 7).get_scalar<double>("time_s") == 1.0);  // one generation kept

  // A writer failing midway (the fill callback throws) leaves both files untouched.
  CHECK_THROWS_AS(hfdem::io::write_file_atomic(
                      path, [](std::FILE* f) { std::fputs("HFDEMCKP partial", f); throw std::runtime_error("disk full"); },
                      {.keep_previous = true}),
                  std::runtime_error);
  CHECK_FALSE(std::filesystem::exists(path + ".tmp"));
  CHECK(archive_reader(path, 7).get_scalar<double>("time_s") == 2.0);
  CHECK(archive_reader(path + ".prev", 7).get_scalar<double>("time_s") == 1.0);

  // An unwritable temporary path: the checkpoint write fails with io_error, nothing changes.
  std::filesystem::create_directory(path + ".tmp");
  CHECK_THROWS_WITH_AS(sample(3.0).write(path), doctest::Contains("state.ckp.tmp"), hfdem::io::io_error);
  CHECK(archive_reader(path, 7).get_scalar<double>("time_s") == 2.0);
  CHECK(archive_reader(path + ".prev", 7).get_scalar<double>("time_s") == 1.0);
}
