// SPDX-License-Identifier: MIT
/// \file `cell_list`: the default neighbour search, a uniform grid built by counting sort
/// (sorted-cell linked cells). Satisfies `search::NeighborSearch`; step 1 of the DEM cycle
/// (MODEL.md §1.1).
///
/// Algorithm, every rebuild:
///  1. bounding box of the particles and the largest radius r_max (no fixed domain needed);
///  2. cell edge h >= 2 r_max + margin, so every pair with gap <= margin lies in the same or
///     an adjacent cell; h grows (bigger cells) when the grid would exceed the cap
///     max(max_cells_per_particle * N, 64) cells, so far-apart clusters or a 1000:1 strip never
///     allocate a huge mostly empty grid;
///  3. counting sort of particle indices into cell order (stable, so ascending index in a cell),
///     with copies of position and radius in that order for contiguous reads;
///  4. for each particle i (OpenMP over fixed contiguous index chunks) scan the 3^D cells
///     around it (each x-row of cells is one contiguous range), keep j > i within the cutoff,
///     order the few hits by j. Chunks concatenated in chunk order give the list sorted by
///     (i, j) with no global sort, identical for any thread count.
/// All work vectors are members and only grow, so a steady-state rebuild does not allocate.
#pragma once
#include "hfdem/core/error.hpp"
#include "hfdem/core/scalar.hpp"
#include "hfdem/search/concepts.hpp"
#include "hfdem/search/particle_view.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <string_view>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace hfdem::search {

namespace detail {
inline int max_threads() {
#ifdef _OPENMP
  return omp_get_max_threads();
#else
  return 1;
#endif
}
}  // namespace detail

/// Linked-cell (counting-sort grid) neighbour search; see the file comment for the algorithm.
template <Dimension D, Scalar S = double>
class cell_list {
 public:
  static constexpr std::string_view name() noexcept { return "cell_list"; }  ///< recorded in checkpoints (model_tag)
  struct params {
    /// Grid cap: at most max(max_cells_per_particle * N, 64) cells [-], >= 1. Bigger cells
    /// are used when the bounding box would need more (sparse or far-apart particles).
    double max_cells_per_particle = 4.0;
    /// Below this many particles the pair scan runs on one thread [-] (a parallel region
    /// costs more than ~2000 particles of scan); the result is the same either way.
    std::size_t parallel_min_particles = 2048;

    void validate() const { require_at_least("max_cells_per_particle", max_cells_per_particle, 1.0); }
  };

  explicit cell_list(const params& p = {}) : params_(p) { params_.validate(); }

  /// \brief Collects every pair with surface gap |xi - xj| - ri - rj <= margin [m], i < j,
  /// sorted by (i, j). Throws invalid_parameter for a negative/NaN margin, a radius <= 0 or
  /// NaN, a non-finite position or mismatched span sizes.
  void rebuild(particle_view<D, S> v, S margin) {
    detail::validate_margin(double(margin));
    detail::validate_view(v);
    pairs_.clear();
    const std::size_t n = v.size();
    if (n < 2) {
      shape_ = {1, 1, 1};
      ncells_ = 1;
      cell_size_ = 0;
      return;
    }
    build_grid(v, margin);
    sort_into_cells(v);
    collect_pairs(v, margin);
  }

  /// Always true: there is no skin, so the list is exact only at the rebuild configuration.
  [[nodiscard]] bool needs_rebuild(particle_view<D, S>) const { return true; }

  [[nodiscard]] std::span<const pair_ij> pairs() const { return pairs_; }

  /// Calls f(i, j) for every pair, in (i, j) order.
  template <class F>
  void for_each_pair(F&& f) const {
    for (const pair_ij p : pairs_) f(p.i, p.j);
  }

  /// 0 [m]: no skin.
  [[nodiscard]] S skin() const { return S(0); }

  /// Cells per axis of the last rebuild (unused axes report 1).
  [[nodiscard]] std::array<std::size_t, 3> grid_shape() const { return shape_; }
  /// Total number of cells of the last rebuild.
  [[nodiscard]] std::size_t cell_count() const { return ncells_; }
  /// Cell edge of the last rebuild [m] (0 when fewer than 2 particles).
  [[nodiscard]] double cell_size() const { return cell_size_; }
  /// The grid cap for n particles [cells].
  [[nodiscard]] std::size_t max_cells(std::size_t n) const {
    const double c = params_.max_cells_per_particle * double(n);
    const double hard = double(std::numeric_limits<index_t>::max());  // keeps cell ids in 32 bits
    return std::size_t(std::max(64.0, std::min(c, hard)));
  }

 private:
  static constexpr int dim = D::value;

  // Step 1-2: bounding box, cell size, grid shape under the cap.
  void build_grid(const particle_view<D, S>& v, S margin) {
    const std::size_t n = v.size();
    std::array<double, 3> lo{0, 0, 0}, hi{0, 0, 0};
    for (int d = 0; d < dim; ++d) lo[d] = hi[d] = double(v.position[0][d]);
    double rmax = 0;
    for (std::size_t i = 0; i < n; ++i) {
      for (int d = 0; d < dim; ++d) {
        const double x = double(v.position[i][d]);
        lo[d] = std::min(lo[d], x);
        hi[d] = std::max(hi[d], x);
      }
      rmax = std::max(rmax, double(v.radius[i]));
    }
    // Cutoff between centres: 2 r_max + margin. The relative 1e-6 (and the float epsilon)
    // keeps cell coordinates computed with rounding error from splitting a pair exactly at
    // the cutoff across non-adjacent cells; the pair test itself is exact.
    const double inflate = 1e-6 + 16 * double(std::numeric_limits<S>::epsilon());
    double h = (2 * rmax + double(margin)) * (1 + inflate);
    std::array<double, 3> extent{0, 0, 0};
    for (int d = 0; d < dim; ++d) extent[d] = hi[d] - lo[d];

    const double cap = double(max_cells(n));
    std::array<double, 3> cells{1, 1, 1};
    bool fits = false;
    for (int iter = 0; iter < 64 && !fits; ++iter) {
      double total = 1;
      int active = 0;
      for (int d = 0; d < dim; ++d) {
        const double q = extent[d] / h;
        cells[d] = std::isfinite(q) ? std::floor(std::min(q, cap)) + 1 : 1;  // overflowed box: one slab
        total *= cells[d];
        active += cells[d] > 1 ? 1 : 0;
      }
      fits = total <= cap;
      // Bigger cells: shrink the cell count by the excess, spread over the axes that have
      // more than one cell.
      if (!fits) h *= std::max(std::pow(total / cap, 1.0 / std::max(active, 1)), 1.0 + 1e-3);
    }
    if (!fits) cells = {1, 1, 1};  // never reached in practice; one cell is always correct
    cell_size_ = h;
    ncells_ = 1;
    for (int d = 0; d < 3; ++d) {
      shape_[d] = (d < dim) ? std::size_t(cells[d]) : 1;
      ncells_ *= shape_[d];
      lo_[d] = lo[d];
      inv_h_[d] = (d < dim && shape_[d] > 1) ? 1.0 / h : 0.0;
    }
  }

  // Cell coordinate of x along axis d, clamped into the grid (clamping only merges cells,
  // which keeps the search conservative).
  std::size_t coord(double x, int d) const {
    const double q = std::floor((x - lo_[d]) * inv_h_[d]);
    const double top = double(shape_[d] - 1);
    return std::size_t(std::clamp(q, 0.0, top));
  }

  std::size_t cell_of(const vec<D, S>& x) const {
    std::size_t c = 0;
    for (int d = dim - 1; d >= 0; --d) c = c * shape_[d] + coord(double(x[d]), d);
    return c;
  }

  // Step 3: counting sort into cell order; after it, cell c holds sorted slots
  // [start_[c], start_[c+1]).
  void sort_into_cells(const particle_view<D, S>& v) {
    const std::size_t n = v.size();
    cell_of_.resize(n);
    start_.assign(ncells_ + 1, 0);
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t c = cell_of(v.position[i]);
      cell_of_[i] = index_t(c);
      ++start_[c + 1];
    }
    for (std::size_t c = 0; c < ncells_; ++c) start_[c + 1] += start_[c];
    sorted_index_.resize(n);
    sorted_position_.resize(n);
    sorted_radius_.resize(n);
    // Fill with start_[c] as a moving cursor (ascending i: ascending index within a cell),
    // then shift back so start_[c] is the first slot of c again.
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t slot = start_[cell_of_[i]]++;
      sorted_index_[slot] = index_t(i);
      sorted_position_[slot] = v.position[i];
      sorted_radius_[slot] = v.radius[i];
    }
    for (std::size_t c = ncells_; c > 0; --c) start_[c] = start_[c - 1];
    start_[0] = 0;
  }

  // Step 4: per-particle scan of the 3^D neighbourhood, j > i only. Particles are split
  // into fixed index chunks (boundaries depend on N only, not on the thread count), handed
  // out dynamically, each writing its own buffer; the buffers are concatenated in chunk
  // order, which is (i, j) order. Dynamic hand-out keeps a descheduled thread on a busy
  // machine from stalling the others for half the work.
  void collect_pairs(const particle_view<D, S>& v, S margin) {
    const std::size_t n = v.size();
    const std::size_t nchunks = std::clamp<std::size_t>(n / chunk_particles, 1, max_chunks);
    if (buffers_.size() < nchunks) buffers_.resize(nchunks);
    counts_.resize(nchunks);
    offsets_.resize(nchunks + 1);
    [[maybe_unused]] const bool parallel =
        n >= params_.parallel_min_particles && detail::max_threads() > 1 && nchunks > 1;
#pragma omp parallel for schedule(dynamic, 1) if (parallel)
    for (std::size_t c = 0; c < nchunks; ++c) {
      const std::size_t i0 = n * c / nchunks;
      const std::size_t i1 = n * (c + 1) / nchunks;
      std::size_t m = 0;
      for (std::size_t i = i0; i < i1; ++i) m = scan_particle(v, margin, index_t(i), buffers_[c], m);
      counts_[c] = m;
    }
    // Serial concatenation: a memory copy of the pair list, cheaper than another barrier.
    offsets_[0] = 0;
    for (std::size_t c = 0; c < nchunks; ++c) offsets_[c + 1] = offsets_[c] + counts_[c];
    pairs_.resize(offsets_[nchunks]);
    for (std::size_t c = 0; c < nchunks; ++c)
      std::copy(buffers_[c].begin(), buffers_[c].begin() + std::ptrdiff_t(counts_[c]),
                pairs_.begin() + std::ptrdiff_t(offsets_[c]));
  }

  // Appends the pairs (i, j > i) to out[m, ...) and returns the new count. `out` is used as
  // raw storage (its size only grows) so the candidate test can write unconditionally and
  // advance by the test result, without a data-dependent branch.
  std::size_t scan_particle(const particle_view<D, S>& v, S margin, index_t i, std::vector<pair_ij>& out,
                            std::size_t m) const {
    const vec<D, S>& xi = v.position[i];
    const S ri = v.radius[i];
    // Cell coordinates from the position (same arithmetic as in sort_into_cells, so the
    // same cell; cheaper than decoding the linear id with integer divisions).
    std::array<std::size_t, 3> ci{0, 0, 0};
    for (int d = 0; d < dim; ++d) ci[d] = coord(double(xi[d]), d);
    const std::size_t x0 = ci[0] > 0 ? ci[0] - 1 : 0;
    const std::size_t x1 = std::min(ci[0] + 1, shape_[0] - 1);
    const std::size_t y0 = ci[1] > 0 ? ci[1] - 1 : 0;
    const std::size_t y1 = std::min(ci[1] + 1, shape_[1] - 1);
    const std::size_t z0 = ci[2] > 0 ? ci[2] - 1 : 0;
    const std::size_t z1 = std::min(ci[2] + 1, shape_[2] - 1);
    const std::size_t first = m;
    for (std::size_t z = z0; z <= z1; ++z)
      for (std::size_t y = y0; y <= y1; ++y) {
        const std::size_t row = (z * shape_[1] + y) * shape_[0];
        const std::size_t kb = start_[row + x0];
        const std::size_t ke = start_[row + x1 + 1];
        if (out.size() < m + (ke - kb)) out.resize(std::max(2 * out.size(), m + (ke - kb) + 64));
        pair_ij* o = out.data();
        for (std::size_t k = kb; k < ke; ++k) {
          const index_t j = sorted_index_[k];
          o[m] = {i, j};
          m += std::size_t((j > i) &
                           detail::within_cutoff<D, S>(xi, ri, sorted_position_[k], sorted_radius_[k], margin));
        }
      }
    // Insertion sort of this particle's few hits by j (all share i).
    for (std::size_t a = first + 1; a < m; ++a) {
      const pair_ij p = out[a];
      std::size_t b = a;
      while (b > first && out[b - 1].j > p.j) {
        out[b] = out[b - 1];
        --b;
      }
      out[b] = p;
    }
    return m;
  }

  params params_;
  std::array<std::size_t, 3> shape_{1, 1, 1};
  std::array<double, 3> lo_{0, 0, 0};
  std::array<double, 3> inv_h_{0, 0, 0};
  std::size_t ncells_ = 1;
  double cell_size_ = 0;
  std::vector<index_t> cell_of_;          // cell id of particle i
  std::vector<std::size_t> start_;        // first sorted slot of each cell (+ end sentinel)
  std::vector<index_t> sorted_index_;     // particle index per sorted slot
  std::vector<vec<D, S>> sorted_position_;
  std::vector<S> sorted_radius_;
  static constexpr std::size_t chunk_particles = 512;  // target particles per work chunk
  static constexpr std::size_t max_chunks = 1024;
  std::vector<std::vector<pair_ij>> buffers_;  // one per chunk, used as raw storage
  std::vector<std::size_t> counts_;            // pairs held by each buffer
  std::vector<std::size_t> offsets_;
  std::vector<pair_ij> pairs_;
};

static_assert(NeighborSearch<cell_list<dim2, double>, dim2, double>);

}  // namespace hfdem::search
