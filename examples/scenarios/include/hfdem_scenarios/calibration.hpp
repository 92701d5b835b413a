// SPDX-License-Identifier: MIT
/// \file The rock calibration suite (SPEC.md §2 R1, MODEL.md §7): for each packing seed one
/// specimen (specimen::generate) and on copies of it the direct tension, UCS, biaxial
/// (sigma_3 = 10, 15, 20, 25 MPa) and Brazilian twins; then the macro-properties per seed
/// (E and nu from the linear part of the UCS curve, UCS, tensile strength, Brazilian
/// strength, cohesion and friction angle from the Mohr–Coulomb fit of the UCS and biaxial
/// peaks) and their mean ± sample standard deviation over the seeds. Seeds and tests run as
/// independent jobs on `threads` std::threads (each simulation single-threaded inside); every
/// job depends only on its seed and test, so results do not depend on the thread count.
///
/// Checkpoint / restart (issue 3 item 5, calibration_checkpointing): the suite file `path`
/// lists the seeds whose specimen is generated (the specimen itself in `path.seed<k>`) and the
/// finished jobs with their results; a running test writes its simulation and loop state to
/// `path.job<j>` every `every` loading cycles. A resumed suite loads the specimens, skips the
/// finished jobs, continues the running tests from their files and runs the rest: its results
/// are bit-identical to an uninterrupted suite's (but the wall times).
#pragma once
#include <hfdem/analysis/macro_properties.hpp>
#include <hfdem/core/error.hpp>
#include <hfdem/io/checkpoint.hpp>
#include <hfdem/lab/brazilian_test.hpp>
#include <hfdem/lab/direct_tension.hpp>
#include <hfdem/lab/history.hpp>
#include <hfdem/lab/uniaxial_test.hpp>
#include <hfdem/model/simulation.hpp>
#include <hfdem/specimen/genesis.hpp>
#include <hfdem/specimen/materials.hpp>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cmath>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <functional>
#include <limits>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace hfdem::experiment {

/// Which tests and how (defaults: SPEC.md §2 suite at SPEC specimen size, 5 seeds).
struct calibration_params {
  bool tension = true;     ///< direct tension
  bool ucs = true;         ///< uniaxial compression (E, nu, UCS)
  bool biaxial = true;     ///< confined compression at every `confinements` value
  bool brazilian = true;   ///< Brazilian disc
  std::vector<double> confinements = {10e6, 15e6, 20e6, 25e6};  ///< sigma_3 [Pa], > 0 each
  std::vector<std::uint64_t> seeds = {1, 2, 3, 4, 5};           ///< packing seeds, >= 1 of them
  double size_factor = 1.0;  ///< specimen width and height x this [-] in (0, 10] (small runs)
  double r_min = 0;          ///< smallest radius [m], >= 0 (0: the material's, SPEC 0.3 mm)
  /// Platen / grip loading (the biaxial tests at biaxial_rate). 1e-7 per cycle with 2x before
  /// the first crack (continuous; set loading.increment for strain-controlled UCS / biaxial
  /// loading with equilibrium holds).
  /// Quasi-static: halving it moves the mean UCS of 3 seeds by -0.9 % (SPEC size), -0.7 % (half
  /// size) and -1.0 % (quarter size, tests/model); docs/calibration.md "Quasi-static loading".
  /// The peak-strain scaling of the UCS (lab::loading_params::cycles_to_peak, expected peaks from
  /// `expected`) is off by default, so the UCS keeps the rate its quasi-static check passed at;
  /// the biaxial tests scale (biaxial_cycles_to_peak). max_rate_factor 6 caps the biaxial factor.
  lab::loading_params loading{
      .strain_rate = 1e-7, .ramp_steps = 500, .elastic_speedup = 2.0, .cycles_to_peak = 0, .max_rate_factor = 6};
  /// UCS: stop at 0.9 x peak (E and nu come from the pre-peak branch, UCS is the peak; no
  /// continuous-loading UCS rose above its peak after this drop, docs/calibration.md).
  lab::stop_params ucs_stop{.post_peak_fraction = 0.9};
  /// Biaxial: only the peak is needed. Stop once sigma_1 - sigma_3 fell to 0.9 x its peak or the
  /// strain passed 1.25 x the peak strain. The deepest dip a biaxial curve recovered from (a
  /// later, higher peak) was 6.9 % (3 seeds x 4 confinements, half size); with 0.9 instead of
  /// 0.8 all 12 peaks are bit-identical and the loading takes 6 % fewer cycles
  /// (docs/calibration.md "Quasi-static loading", docs/performance.md "Calibration").
  lab::stop_params biaxial_stop{.post_peak_fraction = 0.9, .post_peak_strain = 0.25};
  /// Biaxial platen rate [strain per cycle] >= 0; 0: loading.strain_rate (the other loading
  /// settings are those of `loading`). 2e-7: quasi-static by the criterion at the SPEC
  /// size (mortar, 5 seeds: halving it to 1e-7 moves the mean peaks at 10/15/20/25 MPa by
  /// -0.7 / -2.3 / -1.9 / -0.2 %, c by -0.4 %, phi by -0.3 deg; docs/calibration.md) and 46 % fewer
  /// biaxial cycles, the bulk of the suite.
  double biaxial_rate = 2e-7;
  /// Peak-strain scaling of the biaxial tests [cycles] >= 0 (lab::loading_params::cycles_to_peak):
  /// after the first crack the platens load at biaxial_rate x (expected peak strain / (N x
  /// biaxial_rate)), clamped to [1, loading.max_rate_factor]; 0: loading.cycles_to_peak (off by
  /// default). 15 000 (docs/calibration.md "Biaxial peak-strain scaling"): the
  /// biaxial tests are 70-87 % of the suite's cycles, and a rock that peaks at large strains
  /// (sandstone 1 with particle friction: 2-4 %) loads 2.7-5 x faster. Measured cost on the
  /// accepted sandstone 1 fit (SPEC size, 5 seeds): confined peaks +5 ... +8 %, c +3.9 %, phi
  /// +1.1 deg against the plain 2e-7; five-test suite 476 s instead of over 20 minutes.
  double biaxial_cycles_to_peak = 15000;
  /// Strength the rate planning expects (lab::loading_params::cycles_to_peak; never a result): UCS
  /// [Pa], cohesion [Pa], friction angle [deg]; NaN: the material's real-rock targets.
  struct expected_strength {
    double ucs = std::numeric_limits<double>::quiet_NaN();
    double cohesion = std::numeric_limits<double>::quiet_NaN();
    double friction_angle = std::numeric_limits<double>::quiet_NaN();
  } expected{};
  lab::stop_params tension_stop{};
  lab::stop_params brazilian_stop = lab::brazilian_params{}.stop;  ///< the split (brazilian_test.hpp)
  double brazilian_platen_friction = lab::brazilian_params{}.platen_friction;  ///< [-] (lab::brazilian_params::platen_friction)
  double brazilian_loading_angle = lab::brazilian_params{}.loading_angle;  ///< flats, 2a [deg] (lab::brazilian_params::loading_angle)
  analysis::elastic_fit_params fit{};  ///< E/nu window 20-60 % of the UCS peak; plane convention
  unsigned threads = 2;                ///< worker threads [-], >= 1

  void validate() const {
    if (!(tension || ucs || biaxial || brazilian)) throw_invalid("tests (number selected)", 0, "[1, 4]");
    if (seeds.empty()) throw_invalid("seeds (count)", 0, "[1, inf)");
    if (biaxial) {
      if (confinements.empty()) throw_invalid("confinements (count)", 0, "[1, inf)");
      for (double c : confinements) require_positive("confinements", c);
    }
    require_open("size_factor", size_factor, 0, 10.0 + 1e-12);
    require_non_negative("r_min", r_min);
    loading.validate();
    require_non_negative("biaxial_rate", biaxial_rate);
    require_non_negative("biaxial_cycles_to_peak", biaxial_cycles_to_peak);
    biaxial_loading().validate();
    if (!std::isnan(expected.ucs)) require_positive("expected.ucs", expected.ucs);
    if (!std::isnan(expected.cohesion)) require_positive("expected.cohesion", expected.cohesion);
    if (!std::isnan(expected.friction_angle)) require_open("expected.friction_angle", expected.friction_angle, 0, 90);
    ucs_stop.validate();
    biaxial_stop.validate();
    tension_stop.validate();
    brazilian_stop.validate();
    require_closed("brazilian_loading_angle", brazilian_loading_angle, 0, 60);
    require_non_negative("brazilian_platen_friction", brazilian_platen_friction);
    fit.validate();
    if (threads < 1) throw_invalid("threads", 0, "[1, inf)");
  }
  /// \brief sigma_1 - sigma_3 expected at the peak of the test at confinement `sigma3` [Pa] (0:
  /// UCS) for the rate planning: the Mohr–Coulomb envelope of `expected` (or of m's targets
  /// where a value is NaN), sigma_1 - sigma_3 = q + sigma_3 (N - 1), N = tan^2(45 deg + phi / 2),
  /// q = 2 c sqrt(N) (MODEL.md §7), and the target UCS itself at sigma_3 = 0; 0 where the values
  /// needed are missing or not positive (the plain rate).
  double expected_peak_deviator(const specimen::material& m, double sigma3) const {
    auto pick = [](double v, double fallback) { return std::isfinite(v) ? v : fallback; };
    const double ucs_t = pick(expected.ucs, m.targets.ucs.value);
    const double c = pick(expected.cohesion, m.targets.cohesion.value);
    const double phi = pick(expected.friction_angle, m.targets.friction_angle.value);
    const bool envelope = c > 0 && phi > 0 && phi < 90;
    constexpr double pi = 3.14159265358979323846;
    const double t = envelope ? std::tan(pi / 4 + phi * pi / 360) : 0.0;
    if (!(sigma3 > 0)) return ucs_t > 0 ? ucs_t : (envelope ? 2 * c * t : 0.0);
    return envelope ? 2 * c * t + sigma3 * (t * t - 1) : 0.0;
  }
  /// The loading of the biaxial tests: `loading` with biaxial_rate if that is set.
  lab::loading_params biaxial_loading() const {
    lab::loading_params l = loading;
    if (biaxial_rate > 0) l.strain_rate = biaxial_rate;
    if (biaxial_cycles_to_peak > 0) l.cycles_to_peak = biaxial_cycles_to_peak;
    return l;
  }
  /// The suite's UCS test of material m (the caller sets `equilibrium`).
  lab::uniaxial_params ucs_test(const specimen::material& m) const {
    return {.confinement = 0, .loading = loading, .stop = ucs_stop, .expected_peak_deviator = expected_peak_deviator(m, 0)};
  }
  /// The suite's biaxial test at confinements[k] of material m (the caller sets `equilibrium`).
  lab::uniaxial_params biaxial_test(const specimen::material& m, std::size_t k) const {
    return {.confinement = confinements.at(k), .loading = biaxial_loading(), .stop = biaxial_stop,
            .expected_peak_deviator = expected_peak_deviator(m, confinements.at(k))};
  }
};

/// The tests of one seed.
struct seed_run {
  std::uint64_t seed = 0;
  specimen::genesis_report genesis{};
  std::optional<lab::direct_tension_result> tension;
  std::optional<lab::uniaxial_result> ucs;
  std::vector<lab::uniaxial_result> biaxial;  ///< in the order of calibration_params::confinements
  std::optional<lab::brazilian_result> brazilian;
  // Macro-properties of this seed (NaN where the test was not run or the fit failed).
  double young = std::numeric_limits<double>::quiet_NaN();      ///< E [Pa] (chosen convention)
  double poisson = std::numeric_limits<double>::quiet_NaN();    ///< nu [-]
  double young_2d = std::numeric_limits<double>::quiet_NaN();   ///< E_2D [Pa]
  double poisson_2d = std::numeric_limits<double>::quiet_NaN(); ///< nu_2D [-]
  double ucs_stress = std::numeric_limits<double>::quiet_NaN(); ///< [Pa]
  double tensile = std::numeric_limits<double>::quiet_NaN();    ///< direct tensile strength [Pa]
  double brazilian_strength = std::numeric_limits<double>::quiet_NaN();  ///< [Pa]
  double cohesion = std::numeric_limits<double>::quiet_NaN();   ///< [Pa]
  double friction_angle = std::numeric_limits<double>::quiet_NaN();  ///< [deg]
  double wall_time = 0;  ///< summed wall time of this seed's jobs [s]
};

/// Mean ± sample sd of one property over the seeds where it exists.
struct property_stat {
  double mean = std::numeric_limits<double>::quiet_NaN();
  double sd = std::numeric_limits<double>::quiet_NaN();
  std::size_t n = 0;
};

/// The suite's result.
struct calibration_result {
  std::vector<seed_run> seeds;
  property_stat young, poisson, young_2d, poisson_2d, ucs, tensile, brazilian, cohesion, friction_angle;
  double wall_time = 0;  ///< [s]
};

/// mean ± sd of the finite values (sd 0 for a single value).
inline property_stat stat_of(const std::vector<double>& xs) {
  std::vector<double> f;
  for (double x : xs)
    if (std::isfinite(x)) f.push_back(x);
  property_stat s;
  s.n = f.size();
  if (f.empty()) return s;
  if (f.size() == 1) {
    s.mean = f[0];
    s.sd = 0;
    return s;
  }
  const auto m = analysis::mean_sd(f);
  s.mean = m.mean;
  s.sd = m.sd;
  return s;
}

/// \brief Macro-properties of one seed from its tests (MODEL.md §7). E and nu come from the UCS
/// record with its crack counts (cracks_tension + cracks_shear per sample), so that
/// `p.fit.end_before_first_crack` ends the window below the first crack; without that flag the
/// counts are ignored (the 20-60 % window as is). E and nu stay NaN when the window holds too
/// few samples.
inline void extract_properties(seed_run& r, const calibration_params& p) {
  if (r.ucs) {
    r.ucs_stress = r.ucs->peak_stress;
    try {
      const auto& h = r.ucs->history;
      const auto f =
          analysis::elastic_moduli(h.axial_strain(), h.lateral_strain(), h.axial_stress(), h.cracks(), p.fit);
      r.young = f.young;
      r.poisson = f.poisson;
      r.young_2d = f.young_2d;
      r.poisson_2d = f.poisson_2d;
    } catch (const invalid_parameter&) {
    }
  }
  if (r.tension) r.tensile = r.tension->tensile_strength;
  if (r.brazilian) r.brazilian_strength = r.brazilian->tensile_strength;
  std::vector<double> s3, s1;
  if (r.ucs) {
    s3.push_back(0);
    s1.push_back(r.ucs->peak_stress);
  }
  for (const auto& b : r.biaxial) {
    s3.push_back(b.confinement);
    s1.push_back(b.peak_stress);
  }
  if (s3.size() >= 2) {
    try {
      const auto mc = analysis::fit_mohr_coulomb(s3, s1);
      r.cohesion = mc.cohesion;
      r.friction_angle = mc.friction_angle_deg;
    } catch (const invalid_parameter&) {
    }
  }
}

/// Checkpoint / restart of run_calibration (file comment). Files: `path` (the suite),
/// `path.seed<k>` (specimen of the k-th seed), `path.job<j>` (running test j); each written
/// atomically with the previous generation kept as `.prev`.
struct calibration_checkpointing {
  std::string path;          ///< suite checkpoint; empty: no checkpoints
  std::uint64_t every = 0;   ///< loading cycles between checkpoints of a running test (0: none) [-]
  bool resume = false;       ///< continue the suite saved in `path`
  /// Text of every setting that changes the results (stored; a resume with another text is
  /// refused with io::checkpoint_error).
  std::string options;
  /// Called after each recorded sample of a running test, after its checkpoint if one was
  /// due: (job text, loading cycles). Lets a test harness stop the run at a set point.
  std::function<void(const std::string&, std::uint64_t)> after_sample{};
};

/// Version of the calibration checkpoint sections ("cal.*", "test.*"); bump on a layout change.
inline constexpr std::uint32_t calibration_checkpoint_version = 1;

/// Progress callback: (jobs done, jobs total, text of the job just finished).
using calibration_progress = std::function<void(std::size_t, std::size_t, const std::string&)>;

namespace detail {
/// Runs jobs 0..n-1 on `threads` threads (single-threaded OpenMP inside each); rethrows the
/// first exception.
inline void run_jobs(std::size_t n, unsigned threads, const std::function<void(std::size_t)>& job) {
  std::atomic<std::size_t> next{0};
  std::exception_ptr error;
  std::mutex m;
  auto worker = [&] {
#ifdef _OPENMP
    omp_set_num_threads(1);
#endif
    for (;;) {
      const std::size_t k = next.fetch_add(1);
      if (k >= n) return;
      {
        std::lock_guard<std::mutex> lock(m);
        if (error) return;
      }
      try {
        job(k);
      } catch (...) {
        std::lock_guard<std::mutex> lock(m);
        if (!error) error = std::current_exception();
      }
    }
  };
  std::vector<std::thread> pool;
  const unsigned t = std::max(1u, std::min<unsigned>(threads, unsigned(n)));
  for (unsigned i = 1; i < t; ++i) pool.emplace_back(worker);
  worker();
  for (auto& th : pool) th.join();
  if (error) std::rethrow_exception(error);
}
}  // namespace detail

/// \brief Runs the calibration suite for a material (micro-parameters as given in `mat`).
template <class M = specimen::genesis_model>
calibration_result run_calibration(const specimen::material& mat, const calibration_params& p,
                                   const calibration_progress& progress = {},
                                   const calibration_checkpointing& ck = {}) {
  p.validate();
  using clock = std::chrono::steady_clock;
  const auto t_start = clock::now();
  const std::size_t ns = p.seeds.size();
  const specimen::material m = mat;
  specimen::genesis_params gp{.width = m.width * p.size_factor, .height = m.height * p.size_factor,
                              .r_min = p.r_min > 0 ? p.r_min : m.r_min, .ratio = m.ratio};
  gp.validate();
  calibration_result out;
  out.seeds.resize(ns);
  std::vector<simulation<M>> specimens(ns);
  std::vector<specimen::rectangle_vessel> vessels(ns);
  std::vector<double> seconds(ns, 0.0);
  std::mutex mx;
  std::size_t done = 0;
  enum kind { tension, ucs, biaxial, brazilian };
  struct job_t { std::size_t seed; kind k; std::size_t conf; };
  std::vector<job_t> jobs;
  // Longest jobs first (confined tests run furthest), so the threads finish together.
  if (p.biaxial)
    for (std::size_t c = p.confinements.size(); c-- > 0;)
      for (std::size_t s = 0; s < ns; ++s) jobs.push_back({s, biaxial, c});
  for (std::size_t s = 0; s < ns && p.ucs; ++s) jobs.push_back({s, ucs, 0});
  for (std::size_t s = 0; s < ns && p.brazilian; ++s) jobs.push_back({s, brazilian, 0});
  for (std::size_t s = 0; s < ns && p.tension; ++s) jobs.push_back({s, tension, 0});
  const std::size_t total = ns + jobs.size();
  for (auto& r : out.seeds) r.biaxial.resize(p.biaxial ? p.confinements.size() : 0);
  // ---- checkpoints (file comment)
  const bool ckpt = !ck.path.empty();
  std::vector<std::uint8_t> seed_done(ns, 0), job_done(jobs.size(), 0);
  auto refuse = [](const io::archive_reader& r, const std::string& why) {
    throw io::checkpoint_error("hfdem: checkpoint '" + r.path() + "' refused: calibration: " + why);
  };
  auto check_options = [&](const io::archive_reader& r) {
    const auto ver = r.get_scalar<std::uint32_t>("cal.version");
    if (ver != calibration_checkpoint_version)
      refuse(r, "version " + std::to_string(ver) + ", this build reads version " +
                    std::to_string(calibration_checkpoint_version));
    if (r.get_string("cal.options") != ck.options)
      refuse(r, "written with the options\n  " + r.get_string("cal.options") + "\nthis run has\n  " + ck.options);
  };
  auto put_header = [&](io::archive_writer& w) {
    w.put_scalar("cal.version", calibration_checkpoint_version);
    w.put_string("cal.options", ck.options);
  };
  auto job_name = [](std::size_t j) { return "cal.job" + std::to_string(j); };
  auto put_job = [&](io::archive_writer& w, std::size_t j) {
    const job_t& jb = jobs[j];
    const seed_run& r = out.seeds[jb.seed];
    switch (jb.k) {
      case ucs: lab::put_result(w, job_name(j), *r.ucs); break;
      case biaxial: lab::put_result(w, job_name(j), r.biaxial[jb.conf]); break;
      case brazilian: lab::put_result(w, job_name(j), *r.brazilian); break;
      case tension: lab::put_result(w, job_name(j), *r.tension); break;
    }
  };
  // the suite file: which specimens and jobs are done, the finished jobs' results (under mx)
  auto save_suite = [&] {
    io::archive_writer w(io::checkpoint_version);
    put_header(w);
    w.put("cal.seed_done", seed_done);
    w.put("cal.job_done", job_done);
    for (std::size_t s = 0; s < ns; ++s)
      if (seed_done[s]) w.put_scalar("cal.genesis" + std::to_string(s), out.seeds[s].genesis);
    for (std::size_t j = 0; j < jobs.size(); ++j)
      if (job_done[j]) put_job(w, j);
    w.write(ck.path);
  };
  auto seed_file = [&](std::size_t s) { return ck.path + ".seed" + std::to_string(s); };
  auto job_file = [&](std::size_t j) { return ck.path + ".job" + std::to_string(j); };
  if (ckpt && ck.resume) {
    const io::archive_reader r(ck.path, io::checkpoint_version);
    check_options(r);
    seed_done = r.get<std::uint8_t>("cal.seed_done");
    job_done = r.get<std::uint8_t>("cal.job_done");
    if (seed_done.size() != ns || job_done.size() != jobs.size()) refuse(r, "another number of seeds or tests");
    for (std::size_t j = 0; j < jobs.size(); ++j) {
      if (!job_done[j]) continue;
      const job_t& jb = jobs[j];
      seed_run& sr = out.seeds[jb.seed];
      switch (jb.k) {
        case ucs: lab::get_result(r, job_name(j), sr.ucs.emplace()); break;
        case biaxial: lab::get_result(r, job_name(j), sr.biaxial[jb.conf]); break;
        case brazilian: lab::get_result(r, job_name(j), sr.brazilian.emplace()); break;
        case tension: lab::get_result(r, job_name(j), sr.tension.emplace()); break;
      }
      ++done;
    }
    for (std::size_t s = 0; s < ns; ++s) {
      out.seeds[s].seed = p.seeds[s];
      if (!seed_done[s]) continue;
      out.seeds[s].genesis = r.get_scalar<specimen::genesis_report>("cal.genesis" + std::to_string(s));
      io::load_checkpoint(seed_file(s), specimens[s], [&](const io::archive_reader& q) {
        check_options(q);
        vessels[s] = q.get_scalar<specimen::rectangle_vessel>("cal.vessel");
      });
      ++done;
    }
  }
  auto report = [&](std::size_t s, double secs, const std::string& what, std::uint8_t* mark) {
    std::lock_guard<std::mutex> lock(mx);
    seconds[s] += secs;
    ++done;
    if (mark) *mark = 1;
    if (ckpt && mark) save_suite();
    if (progress) progress(done, total, what);
  };
  // One queue: first the specimen of every seed, then every test on its own copy of its seed's
  // specimen. A test taken while its specimen is still being made (on another thread: every
  // genesis job is taken before any test job) waits for it, so no core idles at the end of
  // the genesis round (5 seeds on 2 threads left one core idle for a whole genesis).
  std::mutex ready_mx;
  std::condition_variable ready_cv;
  std::vector<std::uint8_t> ready(seed_done);
  bool genesis_failed = false;
  auto make_specimen = [&](std::size_t s) {
    if (seed_done[s]) return;
    const auto t0 = clock::now();
    auto g = gp;
    g.seed = p.seeds[s];
    out.seeds[s].seed = g.seed;
    vessels[s] = specimen::generate(specimens[s], m, g, out.seeds[s].genesis);
    if (ckpt)
      io::save_checkpoint(seed_file(s), specimens[s], [&](io::archive_writer& w) {
        put_header(w);
        w.put_scalar("cal.vessel", vessels[s]);
      });
    report(s, std::chrono::duration<double>(clock::now() - t0).count(), "genesis seed " + std::to_string(g.seed),
           &seed_done[s]);
    {
      std::lock_guard<std::mutex> lock(ready_mx);
      ready[s] = 1;
    }
    ready_cv.notify_all();
  };
  auto run_test = [&](std::size_t j) {
    if (job_done[j]) return;
    {
      std::unique_lock<std::mutex> lock(ready_mx);
      ready_cv.wait(lock, [&] { return ready[jobs[j].seed] != 0 || genesis_failed; });
      if (genesis_failed) return;  // run_jobs rethrows the genesis error
    }
    const auto t0 = clock::now();
    const job_t& jb = jobs[j];
    const auto& v = vessels[jb.seed];
    auto g = gp;
    g.seed = p.seeds[jb.seed];
    seed_run& r = out.seeds[jb.seed];
    std::string what;
    switch (jb.k) {
      case ucs: what = "ucs"; break;
      case biaxial: what = "biaxial " + std::to_string(p.confinements[jb.conf] / 1e6) + " MPa"; break;
      case brazilian: what = "brazilian"; break;
      case tension: what = "tension"; break;
    }
    what += " seed " + std::to_string(g.seed);
    // a fresh copy of the seed's specimen, or the running test saved in its job file
    std::optional<io::archive_reader> saved;
    auto start = [&]() -> simulation<M> {
      if (!(ckpt && ck.resume && std::filesystem::exists(job_file(j)))) return specimens[jb.seed];
      simulation<M> s;
      io::load_checkpoint(job_file(j), s, [&](const io::archive_reader& q) {
        check_options(q);
        if (q.get_scalar<std::uint64_t>("cal.job") != j) refuse(q, "it holds another job");
        saved.emplace(q);
      });
      return s;
    };
    simulation<M> sim = start();
    lab::loading_checkpoint lc;
    lc.resume = saved ? &*saved : nullptr;
    std::uint64_t next = ck.every;
    if (ckpt && (ck.every > 0 || ck.after_sample))
      lc.at_sample = [&](std::uint64_t cycles, const lab::loading_checkpoint::state_writer& state) {
        if (ck.every > 0 && cycles >= next) {
          next = (cycles / ck.every + 1) * ck.every;
          io::save_checkpoint(job_file(j), sim, [&](io::archive_writer& w) {
            put_header(w);
            w.put_scalar("cal.job", std::uint64_t(j));
            state(w);
          });
        }
        if (ck.after_sample) ck.after_sample(what, cycles);
      };
    switch (jb.k) {
      case ucs: {
        lab::uniaxial_params u = p.ucs_test(mat);
        u.equilibrium = g;
        r.ucs = lab::run_uniaxial(sim, v, u, lc);
        break;
      }
      case biaxial: {
        lab::uniaxial_params u = p.biaxial_test(mat, jb.conf);
        u.equilibrium = g;
        r.biaxial[jb.conf] = lab::run_uniaxial(sim, v, u, lc);
        break;
      }
      case brazilian:
        r.brazilian = lab::run_brazilian(sim, v,
                                    {.loading_angle = p.brazilian_loading_angle,
                                     .platen_friction = p.brazilian_platen_friction,
                                     .loading = p.loading, .stop = p.brazilian_stop, .equilibrium = g},
                                    lc);
        break;
      case tension:
        r.tension = lab::run_direct_tension(sim, v, {.loading = p.loading, .stop = p.tension_stop, .equilibrium = g}, lc);
        break;
    }
    report(jb.seed, std::chrono::duration<double>(clock::now() - t0).count(), what, &job_done[j]);
    if (ckpt) {
      std::error_code ec;  // the suite file now holds the result: the running-test files are stale
      std::filesystem::remove(job_file(j), ec);
      std::filesystem::remove(io::previous_path(job_file(j)), ec);
    }
  };
  detail::run_jobs(ns + jobs.size(), p.threads, [&](std::size_t k) {
    if (k >= ns) return run_test(k - ns);
    try {
      make_specimen(k);
    } catch (...) {
      {
        std::lock_guard<std::mutex> lock(ready_mx);
        genesis_failed = true;
      }
      ready_cv.notify_all();
      throw;
    }
  });
  std::vector<double> e, nu, e2, nu2, u, t, b, c, f;
  for (std::size_t s = 0; s < ns; ++s) {
    auto& r = out.seeds[s];
    r.wall_time = seconds[s];
    extract_properties(r, p);
    e.push_back(r.young);
    nu.push_back(r.poisson);
    e2.push_back(r.young_2d);
    nu2.push_back(r.poisson_2d);
    u.push_back(r.ucs_stress);
    t.push_back(r.tensile);
    b.push_back(r.brazilian_strength);
    c.push_back(r.cohesion);
    f.push_back(r.friction_angle);
  }
  out.young = stat_of(e);
  out.poisson = stat_of(nu);
  out.young_2d = stat_of(e2);
  out.poisson_2d = stat_of(nu2);
  out.ucs = stat_of(u);
  out.tensile = stat_of(t);
  out.brazilian = stat_of(b);
  out.cohesion = stat_of(c);
  out.friction_angle = stat_of(f);
  out.wall_time = std::chrono::duration<double>(clock::now() - t_start).count();
  return out;
}

}  // namespace hfdem::experiment
