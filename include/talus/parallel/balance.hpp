// Load balance: the particles of a river bed sit at the bottom and the debris of a valley in
// its lower reach, so an even split of cells is not an even split of work. This chooses the
// DMDA ownership ranges along one axis from the cost of cells and particles, and reports the
// imbalance (max/mean work per rank) in the log.
//
// Work model: work(cell) = 1 + sphere_cost * (spheres whose centre is in the cell), with
// sphere_cost the cost of one sphere relative to one fluid cell per step (measure it from
// -log_view: time of DEM events per sphere-step over time of fluid events per cell-step, and
// pass it with -dem_balance_sphere_cost). The ranges along `axis` are cut where the cumulative
// work of the cell slabs crosses k/P of the total (each rank keeps at least one cell), the
// other axes keep their split.
//
// Use: a DEM-only scene calls rebalance() (it recreates the decomposition's own DMDA), then
// migrate(). A CFD-DEM scene builds its Decomposition from the grid's cell DMDA, inserts its
// bodies, and calls rebalance_grid() before it creates any fluid field: the grid re-creates
// its DMDAs with the balanced ranges (grid::Grid::set_ownership_ranges, DMDASetOwnershipRanges)
// and the decomposition follows the new cell DMDA; then migrate() (or DemExchange::rebuild).
// Both report the imbalance before and after with PetscPrintf.
//
// During a run (DEM-only scenes, rebalance_during_run): every -dem_balance_interval steps the
// imbalance is measured (one reduction of the sphere histogram) and, above
// -dem_balance_threshold, the DMDA is re-created with balanced ranges (before/after in the log);
// the caller then migrates the bodies (DemExchange::rebuild). A body's state travels whole, so
// counts and momentum are kept and the trajectory changes only by the rounding of the new
// partition's sums (tests/cases/parallel.cmake, parallel_pour_rebalance).
//
// Options (read_balance_options):
//   -dem_balance_axis none|x|y|z   axis along which ranges follow the work (default none)
//   -dem_balance_sphere_cost c     cost of a sphere relative to a fluid cell, >= 0 (default 1)
//   -dem_balance_interval N        steps between imbalance checks during the run (default 0:
//                                  balance at set-up only)
//   -dem_balance_threshold r       re-balance when max/mean work exceeds r >= 1 (default 1.1)
// Covered by tests/mpi/parallel_balance_test.cpp (DEM-only and fluid-grid decompositions).
#pragma once
#include <vector>

#include "talus/dem/particles.hpp"
#include "talus/grid/grid.hpp"
#include "talus/parallel/decomposition.hpp"

namespace talus::parallel {

struct BalanceOptions {
  int axis = -1;  // -1: no balancing
  PetscReal sphere_cost = 1.0;
  PetscInt interval = 0;    // steps between checks during the run; 0: none
  PetscReal threshold = 1.1;  // max/mean work above which a check re-balances
};

PetscErrorCode read_balance_options(MPI_Comm comm, BalanceOptions *options);

struct BalanceReport {
  PetscReal imbalance_before = 1.0;  // max/mean work per rank with the current ranges
  PetscReal imbalance_after = 1.0;   // ... with the chosen ranges
};

// Collective. Ranges (cells per rank, at least `min_cells` each) along options.axis for the
// decomposition's ranks.
PetscErrorCode balanced_ranges(const Decomposition &decomposition, const dem::ParticleStore &store,
                               const BalanceOptions &options, std::vector<PetscInt> *ranges,
                               BalanceReport *report, PetscInt min_cells = 1);

// Collective. max/mean work per rank of the current decomposition.
PetscErrorCode work_imbalance(const Decomposition &decomposition, const dem::ParticleStore &store,
                              PetscReal sphere_cost, PetscReal *max_over_mean);

// Collective. DEM-only decompositions (setup_box): re-creates the DMDA with `ranges` (cells per
// rank) along `axis`, the other axes keeping theirs (restarts take a checkpoint's ranges back).
PetscErrorCode set_ranges(Decomposition &decomposition, int axis, const std::vector<PetscInt> &ranges);

// Collective. DEM-only decompositions (setup_box): re-creates the DMDA with balanced ranges
// and prints the imbalance before and after. Call migrate() afterwards.
PetscErrorCode rebalance(Decomposition &decomposition, const dem::ParticleStore &store,
                         const BalanceOptions &options, BalanceReport *report = nullptr);

// Collective. DEM-only decompositions, called once per step with the step count: every
// options.interval steps, re-balances (rebalance) when the imbalance exceeds options.threshold.
// *changed is true when it did (the same on every rank): migrate the bodies then.
PetscErrorCode rebalance_during_run(Decomposition &decomposition, const dem::ParticleStore &store,
                                    const BalanceOptions &options, PetscInt step, bool *changed);

// Collective. CFD-DEM scenes: `decomposition` was set up from grid.cell_dm(); the grid takes
// balanced ranges along options.axis (other axes keep their split) and the decomposition is
// set up again from the new cell DMDA. Prints the imbalance before and after. Call before any
// field Vec of the grid exists, and migrate afterwards.
PetscErrorCode rebalance_grid(grid::Grid &grid, Decomposition &decomposition,
                              const dem::ParticleStore &store, const BalanceOptions &options,
                              BalanceReport *report = nullptr);

}  // namespace talus::parallel
