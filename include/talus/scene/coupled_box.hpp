// The unresolved CFD-DEM scenes: a fluid in a box (FluidBox: Grid + Fluid, volume-averaged)
// with spheres smaller than its cells (DemSystem, run in parallel by DemExchange on the fluid
// grid's decomposition), coupled through MomentumExchange (include/talus/coupling/exchange.hpp,
// Couette paper ../shared/papers/004, eqs. 1-5). CoupledBox does everything such a scene
// shares; a case derives from it.
//
// One fluid step t -> t + dt_f:
//   1. DEM bookkeeping with ghosts cleared: removal (outlets, bodies leaving the box are an
//      error), insertion (batches, feed, freezing: -dem_insert_*, -dem_feed_*), body count
//      check, halo rebuild (migration);
//   2. sample_fluid: fluid fraction, velocity, pressure gradient and drag coefficient at every
//      sphere, held for the step;
//   3. n = ceil(dt_f / dt_dem) DEM sub-steps of dt_f / n (dt_dem: -coupled_dem_dt, or the DEM
//      contact-time limit), each velocity Verlet with the coupling's kick in place of the
//      translational half-kicks (DemSystem::set_velocity_kick): gravity, contacts, pressure
//      gradient and drag integrated together, stable for any particle response time with
//      -coupling_drag_integration exponential|implicit. When migration reorders the spheres
//      during the sub-steps, the drag impulses so far are deposited first and the fluid is
//      sampled again (no impulse is lost: the exchange balances to round-off on any ranks);
//   4. fluid fraction from the new positions -> Fluid::set_fluid_fraction (eps^{n+1} of VANS
//      continuity); exchange_fields -> Fluid::set_momentum_exchange (S + K (u^n - u^{n+1}));
//   5. Fluid::step(dt_f) (with -coupling_fluid_drag reaction_iterated taken again until the
//      smoothed implicit drag converges: iterated_fluid_step).
// Time step: the fluid's limits (advective CFL, viscous) and a particle CFL: no sphere moves
// more than -coupled_particle_cfl cells in one fluid step.
// Gravity: the fluid's (-gravity, -channel_slope) is the DEM's too; a different -dem_gravity
// is an error.
// DEM walls: a plane wall on every non-periodic side of the fluid box, moving with the fluid
// wall's tangential velocity (the lid), of -coupled_wall_material (turn off with
// -coupled_box_walls false); -dem_walls adds more.
//
// Options: -coupled_material NAME (bodies; default the first material), -coupled_wall_material
// NAME (default the last material), -coupled_box_walls (true), -coupled_dem_dt (0: the DEM
// limit), -coupled_particle_cfl (0.5), and those of the grid, fluid, DEM, insertion, removal
// and coupling parts.
// Time-series columns: the FluidBox columns, then bodies, particle_ke (J), phi_max (largest
// cell solid fraction), substeps, drag_x/y/z (drag force on all particles, step mean, N),
// balance (|fluid momentum gained + particle drag impulse| / |impulse|: round-off),
// fluid_force_x/y/z (every fluid force on all particles, drag and buoyancy, step mean, N),
// work_imbalance (max/mean work per rank of the split in use, measured at set-up and every
// -dem_balance_interval steps: see Balance), then the case's columns. Progress: CFL, Poisson iterations, bodies, sub-steps. Snapshots:
// fields.xmf (FluidBox), coupling.xmf (fluid_fraction, momentum_source, drag_coefficient),
// spheres.xmf and bodies.xmf. Checkpoints: the fluid (FluidBox, /flow), the DEM state
// (parallel/dem_checkpoint.hpp, /dem) with the box's counters (bodies placed, the body count of
// the last fluid-fraction update, steps, the last work imbalance) and the case's (case_counters),
// the ownership ranges along -dem_balance_axis (the coupling's per-body record of the last
// step's mean velocities, dem::FluidStepMotion, is in the bodies' rows, so it comes back with
// each body on whichever rank owns it); on restart the coupling's fluid fraction is the
// checkpointed eps^{n+1}, so a continued run on the same rank count is bit-identical, and on
// another it differs by rounding only (tests/cases/restart.cmake). Log stages
// Fluid, DEM, Coupling around the parts of a step.
//
// Balance (include/talus/parallel/balance.hpp; -dem_balance_axis, -dem_balance_sphere_cost,
// -dem_balance_interval, -dem_balance_threshold): once setup_case() placed the bodies, the work
// per rank (cells + sphere_cost * spheres) is logged, and with an axis the grid's ownership
// ranges follow it (the Couette bed: the deposited grains sit at the bottom, so a split along z
// leaves the top rank with liquid only). Every -dem_balance_interval steps it is measured again
// and logged, and above the threshold the grid is split anew: the fluid's state moves to the new
// layout unchanged (flow::Fluid::repartition), the coupling and the case's fields are re-created
// (repartition_case), the bodies migrate. Counts and momentum are kept; the run differs from an
// un-balanced one by rounding (tests/cases/parallel.cmake, coupled_rebalance). A checkpoint
// keeps the split (restart on the same rank count).
//
// How a scene derives from it (src/scene/<name>.cpp, one line in scene_list.def):
//   class MyBed final : public CoupledBox {
//     PetscErrorCode setup_case() override;     // read -mybed_* options; add or remove DEM
//         // walls (dem_.walls()); place bodies (insertion_.insert(&dem_.particles(), region,
//         // count, velocity, &placed): every rank calls it, each keeps what it owns) or set
//         // fluid initial fields (fluid_.set_velocity). Runs before the first halo build and
//         // fluid-fraction update; ghosts are absent.
//     PetscErrorCode after_step(PetscReal t) override;   // statistics at time t (after the
//         // fluid step; ghosts present: loop over dem_.particles().owned_bodies())
//     std::vector<std::string> case_columns() const override;     // extra time-series
//     PetscErrorCode case_values(std::vector<PetscReal> *values) override;  // columns
//     PetscErrorCode finish_case(PetscReal t) override;  // profiles, CSV, RESULT line
//     std::vector<PetscReal> case_counters() const override;  // state kept between steps
//     PetscErrorCode restore_case_counters(std::span<const PetscReal> c) override;  // (sums
//         // of averages...), the same on every rank, for checkpoints
//     std::vector<PetscReal> case_rank_words() const override;  // this rank's partial sums
//     PetscErrorCode restore_case_rank_words(std::span<const PetscReal> w, bool same_ranks) override;
//   };
// Every hook has a do-nothing default. Cases: settling (src/scene/settling.cpp), packed_bed,
// fluidised_bed.
// Covered by tests/cases/coupling.cmake (the verification cases).
#pragma once
#include <span>
#include <string>
#include <vector>

#include "talus/coupling/body_spheres.hpp"
#include "talus/coupling/exchange.hpp"
#include "talus/dem/insertion.hpp"
#include "talus/dem/output.hpp"
#include "talus/dem/removal.hpp"
#include "talus/dem/system.hpp"
#include "talus/parallel/balance.hpp"
#include "talus/parallel/decomposition.hpp"
#include "talus/parallel/dem_checkpoint.hpp"
#include "talus/parallel/dem_exchange.hpp"
#include "talus/scene/fluid_box.hpp"

namespace talus::scene {

class CoupledBox : public FluidBox {
 public:
  ~CoupledBox() override;
  PetscErrorCode stable_step(StepLimit *limit) override;
  PetscErrorCode step(PetscReal t, PetscReal dt) override;
  std::vector<std::string> series_columns() const final;
  PetscErrorCode series_values(std::vector<PetscReal> *values) final;
  PetscErrorCode progress(std::string *line) override;
  PetscErrorCode write_snapshot(PetscInt index, PetscReal t) override;
  PetscErrorCode finish(PetscReal t) override;
  std::string checkpoint_signature() const override {
    return FluidBox::checkpoint_signature() + " " + parallel::grading_signature(insertion_);
  }
  PetscErrorCode save_checkpoint(PetscViewer hdf5) override;
  PetscErrorCode load_checkpoint(PetscViewer hdf5) override;

 protected:
  // The case's hooks (see above).
  virtual PetscErrorCode setup_case() { return PETSC_SUCCESS; }
  virtual PetscErrorCode after_step(PetscReal t) { return PETSC_SUCCESS; }
  virtual std::vector<std::string> case_columns() const { return {}; }
  virtual PetscErrorCode case_values(std::vector<PetscReal> *values) {
    values->clear();
    return PETSC_SUCCESS;
  }
  virtual std::vector<PetscReal> case_counters() const { return {}; }
  virtual PetscErrorCode restore_case_counters(std::span<const PetscReal>) { return PETSC_SUCCESS; }
  // This rank's share of the case's state (partial sums), restored after the counters on the
  // same rank count; on another, `same_ranks` is false, `words` empty, and the case continues
  // from its counters alone.
  virtual std::vector<PetscReal> case_rank_words() const { return {}; }
  virtual PetscErrorCode restore_case_rank_words(std::span<const PetscReal> words, bool same_ranks) {
    return PETSC_SUCCESS;
  }
  // The grid's layout changed (load balance, see "Balance" above): re-create the case's own
  // Vecs of the grid's DMDAs, keeping what they hold between steps. The fluid's fields and
  // the box's are on the new layout already; the bodies migrate after this.
  virtual PetscErrorCode repartition_case() { return PETSC_SUCCESS; }

  // Step 5 with -coupling_fluid_drag reaction_iterated: the fluid step taken again with the
  // smoothed implicit drag's corrected source until it converges
  // (include/talus/coupling/smoothed_implicit_drag.hpp).
  PetscErrorCode iterated_fluid_step(PetscReal t, PetscReal dt);

  // Helpers for cases.
  PetscMPIInt rank() const { return decomposition_.rank(); }
  // Places one body given by the case (every rank calls it with the same body; its owner
  // keeps it); with b.density 0 (unset) of -coupled_material and its density; the id is assigned
  // here (unique, apart from the insertion's). Ghosts must be absent (setup_case).
  PetscErrorCode place_body(dem::NewBody b);
  // Bodies in the run, all ranks: inserted + placed - removed.
  PetscInt body_count() const { return insertion_.inserted() + placed_ - removal_.removed(); }
  // The owned spheres as the exchange sees them (single-sphere bodies, or the spheres of
  // clumps when any template has several: coupling/body_spheres.hpp).
  PetscErrorCode sphere_view(coupling::SphereView *view);
  PetscReal fluid_density() const { return rho_f_; }
  PetscReal fluid_viscosity() const { return mu_f_; }
  // Mean of a cell field (on grid_.cell_dm(): the pressure, fluid_fraction_) over each cell
  // layer along `axis`, all layers at once (collective).
  PetscErrorCode layer_means(Vec field, int axis, std::vector<PetscReal> *means) const;

  dem::DemSystem dem_;
  dem::Insertion insertion_;
  dem::Removal removal_;
  parallel::Decomposition decomposition_;
  parallel::DemExchange dem_exchange_;
  coupling::CellLayout layout_;
  coupling::MomentumExchange coupling_;
  // The fluid fraction of a fixed porous matrix without drag, multiplying the particles' before
  // the fluid gets it (1: none). For verification scenes (couette_startup); set in setup_case.
  PetscReal matrix_fluid_fraction_ = 1.0;
  Vec fluid_fraction_ = nullptr;  // global, cell DMDA
  Vec source_ = nullptr;          // global, fluid_.vector_dm()
  Vec coefficient_ = nullptr;     // global, cell DMDA

 private:
  // FluidBox's initial-state hook: builds the DEM side and the coupling, then setup_case().
  PetscErrorCode initial_state() final;
  PetscErrorCode read_options();
  // The coupling's layout (CellLayout, MomentumExchange::setup) and the box's Vecs on the
  // grid's current DMDAs (the old ones destroyed).
  PetscErrorCode create_coupling_fields();
  // After the grid took new ownership ranges: the fluid (FluidBox::repartition_fluid), the
  // coupling and the case (repartition_case) on the new layout.
  PetscErrorCode repartition();
  // Once the bodies are placed: rebalance_grid and repartition with -dem_balance_axis, else
  // the imbalance in the log.
  PetscErrorCode balance_at_setup();
  PetscErrorCode add_box_walls(int wall_material);
  PetscErrorCode connect_dem();
  PetscErrorCode sample(const coupling::SphereView &view);
  // Whether any body template has several spheres (the same on every rank: the templates come
  // from -dem_shapes): then the exchange works per sphere and kicks per body (kick_bodies).
  bool clumps() const;
  PetscErrorCode update_fluid_fraction();
  PetscErrorCode max_particle_speed(PetscReal *speed) const;
  parallel::DemState dem_state() { return {dem_, dem_exchange_, insertion_, removal_}; }

  Vec velocity_local_ = nullptr, pressure_local_ = nullptr;  // ghosted copies for sampling
  Vec source_local_ = nullptr;  // the fluid's momentum source S, ghosted, for the grad p
  coupling::BodySpheres body_spheres_;
  io::FieldWriter coupling_writer_;
  dem::ParticleOutput particle_writer_;
  std::string material_, wall_material_;
  bool box_walls_ = true;
  PetscReal dem_dt_ = 0.0, particle_cfl_ = 0.5;
  PetscReal rho_f_ = 0.0, mu_f_ = 0.0;
  PetscInt placed_ = 0;
  int body_material_ = 0;
  PetscInt eps_bodies_ = -1;  // body count of the last fluid-fraction update
  PetscInt substeps_ = 0, steps_ = 0;
  PetscReal phi_max_ = 0.0, balance_ = 0.0;
  dem::Vec3 drag_ = dem::Vec3::Zero(), fluid_force_ = dem::Vec3::Zero();
  PetscLogStage fluid_stage_ = 0, dem_stage_ = 0, coupling_stage_ = 0;
  PetscLogEvent repartition_event_ = 0;
  parallel::BalanceOptions balance_options_;
  bool split_pending_ = false;  // a restart's saved split did not apply (load_checkpoint)
  PetscReal work_imbalance_ = 1.0;  // the last measurement (time-series column)
};

}  // namespace talus::scene
