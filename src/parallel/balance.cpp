// Ownership ranges from the work of cells and spheres (see include/talus/parallel/balance.hpp).
#include "talus/parallel/balance.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <string>

#include <petscviewerhdf5.h>

#include "talus/core/options.hpp"

namespace talus::parallel {

namespace {

// Cell index along `axis` of coordinate x (clamped into the grid).
PetscInt cell_of(const Decomposition &dec, int axis, PetscReal x) {
  const PetscInt n = dec.cells()[axis];
  const PetscReal f = (x - dec.origin()[axis]) / dec.length()[axis] * n;
  return std::clamp<PetscInt>(static_cast<PetscInt>(std::floor(f)), 0, n - 1);
}

// Global sphere histogram H[c * Q + q]: cell c along `axis`, q the rank's coordinate over the
// two other axes (q = i_b + P_b i_c for the other axes b < c).
PetscErrorCode sphere_histogram(const Decomposition &dec, const dem::ParticleStore &store, int axis,
                                std::vector<PetscReal> *hist, PetscInt *Q) {
  const int b = (axis + 1) % 3, c = (axis + 2) % 3;
  const int lo = std::min(b, c), hi = std::max(b, c);
  const auto P = dec.procs();
  PetscFunctionBeginUser;
  *Q = P[lo] * P[hi];
  std::vector<PetscReal> local(dec.cells()[axis] * *Q, 0.0);
  const auto &S = store.spheres();
  for (PetscInt s = 0; s < store.owned_spheres(); ++s) {
    const Vec3 x = dec.wrap(S.position[s]);
    const PetscInt q = dec.slab(lo, x[lo]) + P[lo] * dec.slab(hi, x[hi]);
    local[cell_of(dec, axis, x[axis]) * *Q + q] += 1.0;
  }
  hist->resize(local.size());
  PetscCallMPI(MPI_Allreduce(local.data(), hist->data(), static_cast<int>(local.size()), MPIU_REAL,
                             MPI_SUM, dec.comm()));
  PetscFunctionReturn(PETSC_SUCCESS);
}

// max/mean over ranks of the work with `ranges` along `axis`.
PetscReal imbalance_of(const Decomposition &dec, int axis, const std::vector<PetscInt> &ranges,
                       const std::vector<PetscReal> &hist, PetscInt Q, PetscReal w) {
  const int b = (axis + 1) % 3, c = (axis + 2) % 3;
  const int lo = std::min(b, c), hi = std::max(b, c);
  const auto P = dec.procs();
  PetscReal max_work = 0, total = 0;
  PetscInt start = 0;
  for (std::size_t p = 0; p < ranges.size(); ++p) {
    for (PetscInt q = 0; q < Q; ++q) {
      const PetscInt cells_other = dec.ranges(lo)[q % P[lo]] * dec.ranges(hi)[q / P[lo]];
      PetscReal work = 0;
      for (PetscInt cell = start; cell < start + ranges[p]; ++cell) work += cells_other + w * hist[cell * Q + q];
      max_work = std::max(max_work, work);
      total += work;
    }
    start += ranges[p];
  }
  return total > 0 ? max_work / (total / (ranges.size() * Q)) : 1.0;
}

}  // namespace

PetscErrorCode read_balance_options(MPI_Comm comm, BalanceOptions *options) {
  std::string axis = "none";
  PetscFunctionBeginUser;
  PetscOptionsBegin(comm, "", "DEM load balance", "");
  PetscCall(opt::choice(PetscOptionsObject, "-dem_balance_axis",
                        "Axis along which the ownership ranges follow the work of cells and particles",
                        {"none", "x", "y", "z"}, "none", &axis));
  PetscCall(opt::real(PetscOptionsObject, "-dem_balance_sphere_cost",
                      "Cost of one sphere relative to one fluid cell per step (from -log_view)",
                      options->sphere_cost, &options->sphere_cost, opt::NonNegative));
  PetscCall(opt::integer(PetscOptionsObject, "-dem_balance_interval",
                         "Steps between imbalance checks during the run (logged; re-balanced above "
                         "-dem_balance_threshold with an axis); 0 = balance at set-up only",
                         options->interval, &options->interval, 0));
  PetscCall(opt::real(PetscOptionsObject, "-dem_balance_threshold",
                      "Re-balance during the run when max/mean work per rank exceeds this",
                      options->threshold, &options->threshold, opt::Range{1.0, PETSC_MAX_REAL}));
  PetscOptionsEnd();
  options->axis = axis == "none" ? -1 : axis[0] - 'x';
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode balanced_ranges(const Decomposition &dec, const dem::ParticleStore &store,
                               const BalanceOptions &options, std::vector<PetscInt> *ranges,
                               BalanceReport *report, PetscInt min_cells) {
  const int axis = options.axis;
  PetscFunctionBeginUser;
  PetscCheck(axis >= 0 && axis < 3, dec.comm(), PETSC_ERR_ARG_OUTOFRANGE, "balanced_ranges needs an axis");
  std::vector<PetscReal> hist;
  PetscInt Q;
  PetscCall(sphere_histogram(dec, store, axis, &hist, &Q));
  const PetscInt n = dec.cells()[axis], P = dec.procs()[axis];
  const PetscInt cells_other = dec.cells()[(axis + 1) % 3] * dec.cells()[(axis + 2) % 3];
  std::vector<PetscReal> prefix(n + 1, 0.0);
  for (PetscInt c = 0; c < n; ++c) {
    PetscReal spheres = 0;
    for (PetscInt q = 0; q < Q; ++q) spheres += hist[c * Q + q];
    prefix[c + 1] = prefix[c] + cells_other + options.sphere_cost * spheres;
  }
  PetscCheck(n >= P * min_cells, dec.comm(), PETSC_ERR_USER_INPUT,
             "Cannot balance %" PetscInt_FMT " cells along %c over %" PetscInt_FMT " ranks with at "
             "least %" PetscInt_FMT " cells each; use more cells or fewer ranks.",
             n, 'x' + axis, P, min_cells);
  // Cut k goes where the cumulative work is nearest k/P of the total, keeping min_cells each.
  std::vector<PetscInt> cut(P + 1, 0);
  cut[P] = n;
  for (PetscInt k = 1; k < P; ++k) {
    const PetscReal target = prefix[n] * k / P;
    PetscInt c = static_cast<PetscInt>(std::lower_bound(prefix.begin(), prefix.end(), target) - prefix.begin());
    if (c > 0 && target - prefix[c - 1] < prefix[c] - target) --c;
    cut[k] = std::clamp(c, cut[k - 1] + min_cells, n - (P - k) * min_cells);
  }
  ranges->resize(P);
  for (PetscInt k = 0; k < P; ++k) (*ranges)[k] = cut[k + 1] - cut[k];
  if (report) {
    report->imbalance_before = imbalance_of(dec, axis, dec.ranges(axis), hist, Q, options.sphere_cost);
    report->imbalance_after = imbalance_of(dec, axis, *ranges, hist, Q, options.sphere_cost);
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode work_imbalance(const Decomposition &dec, const dem::ParticleStore &store,
                              PetscReal sphere_cost, PetscReal *max_over_mean) {
  std::vector<PetscReal> hist;
  PetscInt Q;
  PetscFunctionBeginUser;
  PetscCall(sphere_histogram(dec, store, 0, &hist, &Q));
  *max_over_mean = imbalance_of(dec, 0, dec.ranges(0), hist, Q, sphere_cost);
  PetscFunctionReturn(PETSC_SUCCESS);
}

namespace {

PetscErrorCode print_report(const Decomposition &dec, const BalanceOptions &options,
                            const BalanceReport &r, const char *what) {
  PetscFunctionBeginUser;
  PetscCall(PetscPrintf(dec.comm(),
                        "DEM balance of the %s along %c over %d ranks (sphere cost %.3f cells): "
                        "work max/mean %.3f -> %.3f\n",
                        what, 'x' + options.axis, (int)dec.size(), (double)options.sphere_cost,
                        (double)r.imbalance_before, (double)r.imbalance_after));
  PetscFunctionReturn(PETSC_SUCCESS);
}

}  // namespace

PetscErrorCode set_grid_ranges(grid::Grid &grid, Decomposition &dec, int axis,
                               const std::vector<PetscInt> &ranges) {
  PetscFunctionBeginUser;
  PetscCheck(!dec.owns_dmda() && dec.dmda() == grid.cell_dm(), dec.comm(), PETSC_ERR_ARG_WRONGSTATE,
             "set_grid_ranges() needs the decomposition set up from the grid's cell DMDA");
  grid::Grid::OwnershipRanges all;
  for (int d = 0; d < 3; ++d) all[d] = dec.ranges(d);
  all[axis] = ranges;
  const Vec3 origin = dec.origin(), length = dec.length();
  PetscCall(grid.set_ownership_ranges(all));
  PetscCall(dec.setup_from_dmda(grid.cell_dm(), origin, length));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode rebalance_grid(grid::Grid &grid, Decomposition &dec, const dem::ParticleStore &store,
                              const BalanceOptions &options, BalanceReport *report) {
  PetscFunctionBeginUser;
  if (options.axis < 0) PetscFunctionReturn(PETSC_SUCCESS);
  BalanceReport r;
  std::vector<PetscInt> ranges;
  // The fluid stencils need two cells per rank along every axis (grid.hpp).
  PetscCall(balanced_ranges(dec, store, options, &ranges, &r, 2));
  PetscCall(set_grid_ranges(grid, dec, options.axis, ranges));
  PetscCall(print_report(dec, options, r, "fluid grid"));
  if (report) *report = r;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode set_ranges(Decomposition &dec, int axis, const std::vector<PetscInt> &ranges) {
  PetscFunctionBeginUser;
  std::array<std::vector<PetscInt>, 3> all;
  for (int d = 0; d < 3; ++d) all[d] = dec.ranges(d);
  all[axis] = ranges;
  const Vec3 origin = dec.origin(), length = dec.length();
  const std::array<bool, 3> periodic{dec.periodic(0), dec.periodic(1), dec.periodic(2)};
  PetscCall(dec.setup_box(dec.comm(), origin, length, periodic, all, dec.cells()));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode rebalance(Decomposition &dec, const dem::ParticleStore &store,
                         const BalanceOptions &options, BalanceReport *report) {
  PetscFunctionBeginUser;
  if (options.axis < 0) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCheck(dec.owns_dmda(), dec.comm(), PETSC_ERR_ARG_WRONGSTATE,
             "rebalance() re-creates a DEM-only decomposition; with a fluid grid, give "
             "balanced_ranges() to the grid instead");
  BalanceReport r;
  std::vector<PetscInt> ranges;
  PetscCall(balanced_ranges(dec, store, options, &ranges, &r));
  PetscCall(set_ranges(dec, options.axis, ranges));
  PetscCall(print_report(dec, options, r, "DEM box"));
  if (report) *report = r;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode balance_check(const Decomposition &dec, const dem::ParticleStore &store,
                             const BalanceOptions &options, PetscInt step, bool *due,
                             PetscReal *measured, bool now) {
  PetscFunctionBeginUser;
  *due = false;
  const bool scheduled = options.interval > 0 && step > 0 && step % options.interval == 0;
  if (dec.size() == 1 || !(scheduled || now)) PetscFunctionReturn(PETSC_SUCCESS);
  PetscReal imbalance;
  PetscCall(work_imbalance(dec, store, options.sphere_cost, &imbalance));
  if (measured) *measured = imbalance;
  *due = options.axis >= 0 && imbalance > options.threshold;
  PetscCall(PetscPrintf(dec.comm(), "Step %" PetscInt_FMT ": work max/mean %.3f over %d ranks (sphere cost %.3g cells)%s\n",
                        step, (double)imbalance, (int)dec.size(), (double)options.sphere_cost,
                        *due ? ", above -dem_balance_threshold: re-balancing" : ""));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode rebalance_during_run(Decomposition &dec, const dem::ParticleStore &store,
                                    const BalanceOptions &options, PetscInt step, bool *changed,
                                    bool now) {
  PetscFunctionBeginUser;
  PetscCall(balance_check(dec, store, options, step, changed, nullptr, now));
  if (*changed) PetscCall(rebalance(dec, store, options));
  PetscFunctionReturn(PETSC_SUCCESS);
}

namespace {
constexpr const char *ranges_attribute = "balance_ranges";
}  // namespace

PetscErrorCode save_balance_ranges(PetscViewer hdf5, const char *group, const Decomposition &dec,
                                   const BalanceOptions &options) {
  PetscFunctionBeginUser;
  if (options.axis < 0) PetscFunctionReturn(PETSC_SUCCESS);
  std::string ranges;
  for (PetscInt n : dec.ranges(options.axis)) ranges += std::to_string(n) + " ";
  PetscCall(PetscViewerHDF5WriteAttribute(hdf5, group, ranges_attribute, PETSC_STRING, ranges.c_str()));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode load_balance_ranges(PetscViewer hdf5, const char *group, const Decomposition &dec,
                                   const BalanceOptions &options, std::vector<PetscInt> *ranges) {
  PetscBool has = PETSC_FALSE;
  PetscFunctionBeginUser;
  ranges->clear();
  if (options.axis >= 0) PetscCall(PetscViewerHDF5HasAttribute(hdf5, group, ranges_attribute, &has));
  if (!has) PetscFunctionReturn(PETSC_SUCCESS);
  char *text = nullptr;
  PetscCall(PetscViewerHDF5ReadAttribute(hdf5, group, ranges_attribute, PETSC_STRING, nullptr, &text));
  std::istringstream in(text);
  PetscCall(PetscFree(text));
  for (PetscInt n; in >> n;) ranges->push_back(n);
  // On another rank count the saved split does not apply.
  if (ranges->size() != dec.ranges(options.axis).size()) ranges->clear();
  PetscFunctionReturn(PETSC_SUCCESS);
}

}  // namespace talus::parallel
