// SPDX-License-Identifier: MIT
/// \file implicit_solver, a PoreFlowSolver: backward Euler on the pipe network (unconditionally
/// stable), the implicit counterpart of MODEL.md §8.4 eq. (4-5):
///
///   V_d / K_f (P_d^{n+1} - P_d^n) / dt = sum_j C_dj (P_j^{n+1} - P_d^{n+1}) + Q_src,d - dV_d / dt
///
/// Boundary reservoirs enter the diagonal and the right-hand side; fixed-pressure domains are
/// Dirichlet rows eliminated symmetrically (row = identity, their coupling moved to the
/// right-hand side), so the matrix stays symmetric positive definite (storage V/(K_f dt) > 0 on
/// every free diagonal). Only its lower triangle is stored; the sparsity pattern (all pipes,
/// whatever is fixed) is built and analysed once per network.
///
/// Linear solve (implicit_params::method, docs/flow.md "Implicit solve"):
///  * pcg_ldlt: conjugate gradients preconditioned by the LDL^T factor M of the matrix
///    of an earlier step, warm-started from the last pressures and stopped as pcg below. While
///    the matrix changes little (quasi-static loading: storage and conductances drift by a few
///    per cent per flow step), M^-1 A is close to the identity and CG needs 1-4 iterations, each
///    a product with A and two triangular solves with M's factor. A step that has not converged
///    after refactor_iterations factorises its own matrix and solves directly (the new M;
///    counted in implicit_stats::factorisations). The answer depends on which matrix M was
///    factorised from, so a checkpoint stores M's values (factor_values(), restore_factor();
///    flow/coupling_checkpoint.hpp) and a restart factorises the same matrix. Where many pipes
///    change by orders of magnitude between flow steps (contacts switching between the two
///    branches of the residual-closure law, e.g. bench_coupled's dynamic specimen) every step
///    refactorises and costs the direct solve plus refactor_iterations wasted iterations
///    (docs/performance.md). Not the default: on bench_coupled it measured 0.86 x pcg's speed
///    after a mechanical step, and on the coarse R3 runs (set by the mechanics) no difference.
///  * pcg (default): conjugate gradients (Eigen::ConjugateGradient) preconditioned by the
///    diagonal of this step's matrix (Jacobi), warm-started from the last pressures x0: CG solves
///    A dx = r0 = b - A x0 and stops at |b - A x| <= tolerance |r0| (Euclidean norms [m^3/s]),
///    i.e. relative to the step's own change, not to |b|, which the storage term's V P / (K dt)
///    dominates (a criterion on |b| would accept a pressure change with a relative error of
///    |b| / |r0| x tolerance). The Jacobi-scaled matrix has a condition number of about
///    1 + 4 dt / dt_explicit (Gershgorin: storage diagonal against the pipes, dt_explicit =
///    explicit_solver::critical_dt), so CG needs few iterations where the flow step is a
///    few explicit steps or less (a quasi-static injection's matrix pores) and about
///    sqrt(dt / dt_explicit) ln(2 / tolerance) / 2 beyond; a step that does not converge within
///    max_iterations is solved by the direct factorisation instead (a fallback, counted and
///    flagged in implicit_stats: it is never silent). An incomplete Cholesky preconditioner
///    (Eigen::IncompleteCholesky) was tried on bench_coupled's specimen at dt = 1e-4 s: 41
///    instead of 49 iterations at tolerance 1e-8, but building it each step took about half
///    the time of the LDL^T factorisation, so Jacobi it is. The unbooked residual is the
///    ledger's only error: |imbalance| <= dt sum_d |r_d| (mass_ledger).
///  * direct: Eigen::SimplicialLDLT factorisation every step (analyzePattern once per
///    network), exact to round-off.
/// pcg and direct depend on the current state only (pressures, volumes, conductances), so a
/// restart from a checkpoint continues bit-identically; pcg_ldlt does with the stored factor.
///
/// Pressure floor (fluid_params::pressure_floor): applied after the solve by clipping P < 0 to
/// 0. This is not a complementarity solution: it breaks exact mass balance, and the volume it
/// creates, sum V (0 - P) / K_f, is booked in mass_ledger::floor_added. Pipe flows and the
/// ledger use the unclipped solution, so the ledger balances to solver precision.
/// floor_added() gives the clipped volume per domain for the last step (e.g. the cavitation
/// void of the wellbore, hfdem_scenarios/hydraulic_fracture.hpp).
///
/// Extra compliance (option, set_extra_compliance): a per-domain storage C_d [m^3/Pa] added to
/// the fluid's, (V_d / K_f + C_d) (P^{n+1} - P^n) / dt on the left (e.g. the injection system's
/// compliance at the wellbore, hfdem_scenarios/hydraulic_fracture.hpp); the ledger books C_d dP in
/// `compressed` and the floor's share as (V_d / K_f + C_d) (0 - P). Empty (default) = none, and
/// the arithmetic is then exactly the plain scheme's.
/// The only header of the library that includes <Eigen/Sparse>.
#pragma once
#include <hfdem/core/error.hpp>
#include <hfdem/core/scalar.hpp>
#include <hfdem/flow/domain_network.hpp>
#include <hfdem/flow/flow_state.hpp>

#include <Eigen/Sparse>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace hfdem::flow {

/// How implicit_solver solves its linear system (file comment).
enum class implicit_method : std::uint8_t {
  pcg,       ///< conjugate gradients preconditioned by the diagonal, LDL^T fallback (default)
  direct,    ///< sparse LDL^T factorisation every step
  pcg_ldlt   ///< conjugate gradients preconditioned by an earlier step's LDL^T factor
};

template <Scalar S = double>
struct implicit_params {
  implicit_method method = implicit_method::pcg;
  /// pcg and pcg_ldlt stop: residual reduction |b - A x| / |b - A x0| [-], in (0, 1e-3] (file
  /// comment; its effect on the R3 breakdowns: docs/performance.md "Flow step").
  S tolerance = S(1e-10);
  /// pcg: CG iterations before the step is solved by the direct factorisation instead, >= 1 (100:
  /// about the cost of one factorisation on bench_coupled's 30 000 domains).
  int max_iterations = 100;
  /// pcg_ldlt: CG iterations on the old factor before the step factorises its own matrix and
  /// solves directly instead, >= 1 (one iteration on the old factor costs about 1/10 of a
  /// factorisation on bench_coupled's 30 000 domains; docs/flow.md "Implicit solve").
  int refactor_iterations = 4;
  void validate() const {
    if (!(tolerance > 0 && tolerance <= S(1e-3))) throw_invalid("tolerance", double(tolerance), "(0, 1e-3]");
    require_at_least("max_iterations", double(max_iterations), 1.0);
    require_at_least("refactor_iterations", double(refactor_iterations), 1.0);
  }
};

/// Counters of implicit_solver's linear solves (since construction or reset_stats()).
struct implicit_stats {
  std::uint64_t steps = 0;            ///< step() calls
  std::uint64_t cg_iterations = 0;    ///< CG iterations in all
  std::uint64_t fallbacks = 0;        ///< pcg steps that did not converge and were solved directly
  std::uint64_t factorisations = 0;   ///< LDL^T factorisations (direct: one per step)
  int last_iterations = 0;            ///< CG iterations of the last step (0: direct, or x0 already exact)
  bool last_fallback = false;         ///< the last step fell back to the direct solve
};

template <Scalar S = double>
class implicit_solver {
 public:
  /// The solver's name in checkpoints (flow/coupling_checkpoint.hpp).
  static std::string name() { return "implicit_solver"; }
  using scalar = S;
  using params = implicit_params<S>;
  using matrix = Eigen::SparseMatrix<S, Eigen::ColMajor, int>;

  explicit implicit_solver(const params& p = params{}) : p_(p) { p_.validate(); }
  const params& parameters() const { return p_; }
  /// Solve counters (file comment: a fallback is reported here).
  const implicit_stats& stats() const { return stats_; }
  void reset_stats() { stats_ = implicit_stats{}; }

  /// Backward Euler has no stability limit: +inf [s]. Accuracy sets the step.
  S stable_dt(const domain_network<S>&, const flow_state<S>&) const {
    return std::numeric_limits<S>::infinity();
  }

  /// Forget the analysed pattern (call when the network object is replaced in place).
  void reset() { net_ = nullptr; }

  /// pcg_ldlt state for a bit-identical restart (flow/coupling_checkpoint.hpp): the matrix
  /// values the factor in use was computed from (empty: none).
  std::span<const S> factor_values() const {
    return factor_valid_ ? std::span<const S>(factor_values_) : std::span<const S>();
  }
  /// Restores factor_values(): the values are factorised at the next step (on the pattern of
  /// its network; a length that does not fit it throws there).
  void restore_factor(std::vector<S> values) {
    net_ = nullptr;
    pending_factor_ = std::move(values);
  }

  /// \brief Extra storage C_d [m^3/Pa] per domain (file comment), each >= 0 and finite; an
  /// empty span removes it. Its length must equal the network's domain count at step().
  void set_extra_compliance(std::span<const S> c) {
    for (std::size_t d = 0; d < c.size(); ++d) {
      require_finite("extra_compliance", double(c[d]));
      require_non_negative("extra_compliance", double(c[d]));
    }
    extra_.assign(c.begin(), c.end());
  }
  /// The extra storage per domain [m^3/Pa] (empty: none).
  std::span<const S> extra_compliance() const { return extra_; }

  /// \brief Advances the pressures by dt [s] with one backward-Euler solve.
  /// dV_d = net.volume(d) - st.last_volume[d] is consumed by this call.
  void step(const domain_network<S>& net, flow_state<S>& st, S dt) {
    st.check(net);
    require_positive("dt", double(dt));
    if (net_ != &net || nd_ != net.num_domains() || np_ != net.num_pipes()) analyze(net);
    const std::size_t nd = nd_;
    const auto V = net.volumes();
    const auto pipes = net.pipes();
    const S kf = st.fluid.bulk_modulus;
    const bool extra = !extra_.empty();
    if (extra && extra_.size() != nd)
      throw invalid_parameter("hfdem: parameter 'extra_compliance' has " + std::to_string(extra_.size()) +
                              " entries, the network " + std::to_string(nd) + " domains");
    S* val = A_.valuePtr();
    std::fill(val, val + A_.nonZeros(), S(0));
    for (std::size_t d = 0; d < nd; ++d) {
      if (st.fixed[d]) {                                         // Dirichlet row
        val[diag_[d]] = S(1);
        rhs_[Eigen::Index(d)] = st.pressure[d];
      } else {
        const S c = extra ? (V[d] / kf + extra_[d]) / dt : V[d] / (kf * dt);  // storage (file comment)
        val[diag_[d]] = c;
        rhs_[Eigen::Index(d)] = c * st.pressure[d] + st.source[d] - (V[d] - st.last_volume[d]) / dt;
      }
    }
    for (std::size_t k = 0; k < pipes.size(); ++k) {
      const network_pipe& p = pipes[k];
      const S c = st.conductance[k];
      const bool fa = st.fixed[p.a] != 0;
      if (p.to_reservoir) {
        if (!fa) {
          val[diag_[p.a]] += c;
          rhs_[Eigen::Index(p.a)] += c * st.reservoir_pressure[p.b];
        }
        continue;
      }
      const bool fb = st.fixed[p.b] != 0;
      if (!fa && !fb) {
        val[diag_[p.a]] += c;
        val[diag_[p.b]] += c;
        val[off_[k]] -= c;
      } else if (!fa) {
        val[diag_[p.a]] += c;
        rhs_[Eigen::Index(p.a)] += c * st.pressure[p.b];
      } else if (!fb) {
        val[diag_[p.b]] += c;
        rhs_[Eigen::Index(p.b)] += c * st.pressure[p.a];
      }
    }
    solve(st);

    q_.resize(np_);
    qv_.assign(np_, S(0));
    detail::account_pipe_flows<S>(net, st, std::span<const S>(x_.data(), nd), dt, q_, qv_);
    auto& L = st.ledger;
    floor_.assign(nd, S(0));
    for (std::size_t d = 0; d < nd; ++d) {
      if (st.fixed[d]) continue;
      const S p_old = st.pressure[d];
      S p_new = x_[Eigen::Index(d)];
      L.injected += st.source[d] * dt;
      L.volume_change += V[d] - st.last_volume[d];
      if (st.fluid.pressure_floor && p_new < S(0)) {
        const S added = extra ? -p_new * (V[d] / kf + extra_[d]) : -p_new * V[d] / kf;
        L.floor_added += added;
        floor_[d] = added;
        p_new = S(0);
      }
      L.compressed += V[d] * (p_new - p_old) / kf;
      if (extra) L.compressed += extra_[d] * (p_new - p_old);
      st.pressure[d] = p_new;
    }
    for (std::size_t d = 0; d < nd; ++d) st.last_volume[d] = V[d];
    detail::finish_rates<S>(net, st, qv_, dt);
    st.time += dt;
  }

  /// Fluid volume the P >= 0 floor added to each domain in the last step() [m^3] (its share of
  /// mass_ledger::floor_added; empty before the first step).
  std::span<const S> floor_added() const { return floor_; }

 private:
  // A_ factorised (ldlt_); pcg_ldlt keeps the factorised values for a checkpoint (factor_values()).
  void factorise() {
    if (!ldlt_analyzed_) {
      ldlt_.analyzePattern(A_);
      ldlt_analyzed_ = true;
    }
    ldlt_.factorize(A_);
    if (ldlt_.info() != Eigen::Success) throw simulation_error("hfdem: implicit flow matrix factorisation failed");
    ++stats_.factorisations;
    factor_valid_ = true;
    if (p_.method == implicit_method::pcg_ldlt) factor_values_.assign(A_.valuePtr(), A_.valuePtr() + A_.nonZeros());
  }

  void solve_direct() {
    factorise();
    x_ = ldlt_.solve(rhs_);
    if (ldlt_.info() != Eigen::Success) throw simulation_error("hfdem: implicit flow solve failed");
  }

  // x_ := the solution of A x = rhs_ (file comment, "Linear solve").
  void solve(const flow_state<S>& st) {
    ++stats_.steps;
    stats_.last_iterations = 0;
    stats_.last_fallback = false;
    if (p_.method == implicit_method::direct || nd_ == 0) return solve_direct();
    if (p_.method == implicit_method::pcg_ldlt) return solve_pcg_ldlt(st);
    // warm start x0 = the last pressures (exact on the Dirichlet rows, whose r0 is 0)
    for (std::size_t d = 0; d < nd_; ++d) x_[Eigen::Index(d)] = st.pressure[d];
    r0_.noalias() = rhs_ - A_.template selfadjointView<Eigen::Lower>() * x_;
    if (!(r0_.squaredNorm() > S(0))) return;   // x0 solves it (nothing changed)
    if (!cg_analyzed_) {
      cg_.analyzePattern(A_);
      cg_analyzed_ = true;
    }
    cg_.setTolerance(p_.tolerance);
    cg_.setMaxIterations(p_.max_iterations);
    cg_.factorize(A_);   // the Jacobi preconditioner: this step's diagonal
    dx_ = cg_.solve(r0_);   // |r0 - A dx| <= tolerance |r0|
    stats_.last_iterations = int(cg_.iterations());
    stats_.cg_iterations += std::uint64_t(cg_.iterations());
    if (cg_.info() == Eigen::Success) {
      x_ += dx_;
      return;
    }
    ++stats_.fallbacks;   // not converged within max_iterations: the direct solve
    stats_.last_fallback = true;
    solve_direct();
  }

  // pcg_ldlt (file comment): CG on A dx = b - A x0 preconditioned by the factor of the matrix
  // last factorised, M = L D L^T. The Dirichlet rows of this step are rows of the identity
  // without coupling, so their residual stays 0 when the preconditioned residual is masked
  // there (the preconditioner is then M^-1 restricted to the free rows, still SPD).
  void solve_pcg_ldlt(const flow_state<S>& st) {
    if (!factor_valid_) return solve_direct();
    for (std::size_t d = 0; d < nd_; ++d) x_[Eigen::Index(d)] = st.pressure[d];
    fixed_rows_.clear();
    for (std::size_t d = 0; d < nd_; ++d)
      if (st.fixed[d]) fixed_rows_.push_back(Eigen::Index(d));
    const auto A = A_.template selfadjointView<Eigen::Lower>();
    r0_.noalias() = rhs_ - A * x_;
    const S r2 = r0_.squaredNorm();
    if (!(r2 > S(0))) return;   // x0 solves it (nothing changed)
    const S stop = p_.tolerance * p_.tolerance * r2;
    auto precondition = [&] {
      z_ = ldlt_.solve(r0_);
      for (const Eigen::Index d : fixed_rows_) z_[d] = S(0);
    };
    precondition();
    dx_ = z_;   // the search direction
    S rz = r0_.dot(z_);
    int it = 0;
    bool converged = false;
    while (it < p_.refactor_iterations) {
      q_cg_.noalias() = A * dx_;
      const S alpha = rz / dx_.dot(q_cg_);
      x_ += alpha * dx_;
      r0_ -= alpha * q_cg_;
      ++it;
      if (r0_.squaredNorm() <= stop) {
        converged = true;
        break;
      }
      precondition();
      const S rz_new = r0_.dot(z_);
      dx_ = z_ + (rz_new / rz) * dx_;
      rz = rz_new;
    }
    stats_.last_iterations = it;
    stats_.cg_iterations += std::uint64_t(it);
    if (converged) return;
    solve_direct();   // the old factor no longer fits: this step's own (the new M)
  }

  // Pattern: every diagonal, and (max(a,b), min(a,b)) for every internal pipe.
  void analyze(const domain_network<S>& net) {
    nd_ = net.num_domains();
    np_ = net.num_pipes();
    const auto pipes = net.pipes();
    std::vector<Eigen::Triplet<S, int>> t;
    t.reserve(nd_ + np_);
    for (std::size_t d = 0; d < nd_; ++d) t.emplace_back(int(d), int(d), S(1));
    for (const network_pipe& p : pipes)
      if (!p.to_reservoir) t.emplace_back(int(std::max(p.a, p.b)), int(std::min(p.a, p.b)), S(-1));
    A_.resize(Eigen::Index(nd_), Eigen::Index(nd_));
    A_.setFromTriplets(t.begin(), t.end());
    A_.makeCompressed();
    auto find = [&](std::size_t row, std::size_t col) {
      const int* inner = A_.innerIndexPtr();
      const int* b = inner + A_.outerIndexPtr()[col];
      const int* e = inner + A_.outerIndexPtr()[col + 1];
      return std::size_t(std::lower_bound(b, e, int(row)) - inner);
    };
    diag_.resize(nd_);
    for (std::size_t d = 0; d < nd_; ++d) diag_[d] = find(d, d);
    off_.assign(np_, 0);
    for (std::size_t k = 0; k < np_; ++k)
      if (!pipes[k].to_reservoir) off_[k] = find(std::max(pipes[k].a, pipes[k].b), std::min(pipes[k].a, pipes[k].b));
    ldlt_analyzed_ = cg_analyzed_ = false;   // analysed when first needed
    factor_valid_ = false;
    if (!pending_factor_.empty()) {   // restored by load_state(): factorise the saved matrix
      if (pending_factor_.size() != std::size_t(A_.nonZeros()))
        throw invalid_parameter("hfdem: parameter 'implicit_solver state' has " + std::to_string(pending_factor_.size()) +
                                " matrix entries, the network's pattern " + std::to_string(A_.nonZeros()));
      std::copy(pending_factor_.begin(), pending_factor_.end(), A_.valuePtr());
      factorise();
      --stats_.factorisations;   // a restored factor, not one of this run's
      pending_factor_.clear();
    }
    rhs_.resize(Eigen::Index(nd_));
    x_.resize(Eigen::Index(nd_));
    net_ = &net;
  }

  using preconditioner = Eigen::DiagonalPreconditioner<S>;

  params p_;
  implicit_stats stats_;
  const domain_network<S>* net_ = nullptr;
  std::size_t nd_ = 0, np_ = 0;
  matrix A_;
  Eigen::SimplicialLDLT<matrix, Eigen::Lower> ldlt_;
  Eigen::ConjugateGradient<matrix, Eigen::Lower, preconditioner> cg_;
  bool ldlt_analyzed_ = false, cg_analyzed_ = false;
  bool factor_valid_ = false;             ///< ldlt_ holds a factor of this pattern
  std::vector<S> factor_values_;          ///< pcg_ldlt: the matrix values ldlt_ factorised
  std::vector<S> pending_factor_;         ///< load_state(): values to factorise at the next analyze
  std::vector<Eigen::Index> fixed_rows_;
  std::vector<std::size_t> diag_, off_;
  Eigen::Matrix<S, Eigen::Dynamic, 1> rhs_, x_, r0_, dx_, z_, q_cg_;
  std::vector<S> q_, qv_, floor_;
  std::vector<S> extra_;   ///< extra compliance per domain [m^3/Pa] (empty: none)
};

}  // namespace hfdem::flow
