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
// migrate(). A CFD-DEM scene (scene::CoupledBox, include/talus/scene/coupled_box.hpp) builds its
// Decomposition from the grid's cell DMDA and calls rebalance_grid() once its bodies are placed
// (for the Couette bed: after the deposition) and during the run: the grid re-creates its DMDAs
// with the balanced ranges (grid::Grid::set_ownership_ranges, DMDASetOwnershipRanges) and the
// decomposition follows the new cell DMDA; the scene then moves its fields to the new layout
// (flow::Fluid::repartition, parallel::transfer_field) and migrates the bodies
// (DemExchange::rebuild). Both report the imbalance before and after with PetscPrintf.
//
// During a run (balance_check): every -dem_balance_interval steps the imbalance is measured
// (one reduction of the sphere histogram) and logged; with an axis and above
// -dem_balance_threshold the ranges are chosen again (rebalance_during_run for DEM-only scenes,
// rebalance_grid for coupled ones; before/after in the log). A body's state travels whole and a
// field's values move unchanged, so counts and momentum are kept and the trajectory changes
// only by the rounding of the new partition's sums (tests/cases/parallel.cmake,
// parallel_pour_rebalance and coupled_rebalance).
// Checkpoints keep the ranges along the axis (save_balance_ranges); a restart on the same rank
// count takes them back before the bodies and fields (load_balance_ranges).
//
// Options (read_balance_options):
//   -dem_balance_axis none|x|y|z   axis along which ranges follow the work (default none)
//   -dem_balance_sphere_cost c     cost of a sphere relative to a fluid cell, >= 0 (default 1)
//   -dem_balance_interval N        steps between imbalance checks during the run, >= 0; each
//                                  check is logged, also without an axis (default 0: balance at
//                                  set-up only)
//   -dem_balance_threshold r       re-balance when max/mean work exceeds r >= 1 (default 1.1)
// Covered by tests/mpi/parallel_balance_test.cpp (DEM-only and fluid-grid decompositions) and
// tests/cases/parallel.cmake (coupled_rebalance: a coupled run re-balanced mid-run).
#pragma once
#include <petscviewer.h>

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

// Collective, called once per step with the step count: every options.interval steps (never
// on one rank) measures max/mean work, logs it and puts it in *measured (if given; untouched
// on other steps); *due is true (on every rank) when options has an axis and the imbalance
// exceeds options.threshold. `now` checks on this step whatever the interval: the first step
// after a restart whose saved split did not apply (load_balance_ranges gave none).
PetscErrorCode balance_check(const Decomposition &decomposition, const dem::ParticleStore &store,
                             const BalanceOptions &options, PetscInt step, bool *due,
                             PetscReal *measured = nullptr, bool now = false);

// Collective. DEM-only decompositions: balance_check, and rebalance() when due. *changed is
// true when it did (the same on every rank): migrate the bodies then. `now` as balance_check.
PetscErrorCode rebalance_during_run(Decomposition &decomposition, const dem::ParticleStore &store,
                                    const BalanceOptions &options, PetscInt step, bool *changed,
                                    bool now = false);

// Collective. CFD-DEM scenes: `decomposition` was set up from grid.cell_dm(); the grid takes
// `ranges` along `axis` (other axes keep their split) and the decomposition is set up again
// from the new cell DMDA. Vecs made earlier keep the old layout: move them
// (flow::Fluid::repartition, transfer_field), and migrate the bodies afterwards.
PetscErrorCode set_grid_ranges(grid::Grid &grid, Decomposition &decomposition, int axis,
                               const std::vector<PetscInt> &ranges);

// Collective. CFD-DEM scenes: set_grid_ranges with the balanced ranges along options.axis
// (at least two cells per rank, what the fluid stencils need); prints the imbalance before and
// after. Nothing happens without an axis.
PetscErrorCode rebalance_grid(grid::Grid &grid, Decomposition &decomposition,
                              const dem::ParticleStore &store, const BalanceOptions &options,
                              BalanceReport *report = nullptr);

// Collective. Checkpoints: the ranges along options.axis as attribute balance_ranges of
// `group` (nothing without an axis); load gives them back, or none (empty) when the file has
// none or another number of ranks wrote it (the set-up's split then stands).
PetscErrorCode save_balance_ranges(PetscViewer hdf5, const char *group, const Decomposition &decomposition,
                                   const BalanceOptions &options);
PetscErrorCode load_balance_ranges(PetscViewer hdf5, const char *group, const Decomposition &decomposition,
                                   const BalanceOptions &options, std::vector<PetscInt> *ranges);

}  // namespace talus::parallel
