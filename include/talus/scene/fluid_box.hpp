// The pure-flow scenes: a fluid in a box (talus::grid::Grid + talus::flow::Fluid) with
// per-case initial conditions and end-of-run outputs. FluidBox does everything a flow-only
// scene shares (set-up, stepping, time-series columns, progress, snapshots); a case overrides
// initial_state() and finish_case(). Cases: cavity, taylor_green, channel (Poiseuille and
// Couette), two_layer, in src/scene/<name>.cpp.
//
// Time-series columns: cfl, poisson_its, div_max (max |div u| after projection, 1/s),
// kinetic_energy (J), speed_max (largest face velocity, m/s).
// Snapshots (XDMF + HDF5, <output_dir>/fields.xmf): pressure, cell-centred velocity,
// eddy_viscosity, and density and viscosity when they vary in space.
// Checkpoints: the fluid's state (Fluid::save_checkpoint, group /flow); the cases keep no other
// state between steps. The signature is the grid's (Fluid::checkpoint_signature).
#pragma once
#include <vector>

#include "talus/flow/fluid.hpp"
#include "talus/grid/grid.hpp"
#include "talus/io/fields.hpp"
#include "talus/scene/scene.hpp"

namespace talus::scene {

class FluidBox : public Scene {
 public:
  ~FluidBox() override;
  PetscErrorCode setup(const RunContext &ctx) override;
  PetscErrorCode stable_step(StepLimit *limit) override;
  PetscErrorCode step(PetscReal t, PetscReal dt) override;
  std::vector<std::string> series_columns() const override;
  PetscErrorCode series_values(std::vector<PetscReal> *values) override;
  PetscErrorCode progress(std::string *line) override;
  PetscErrorCode write_snapshot(PetscInt index, PetscReal t) override;
  PetscErrorCode finish(PetscReal t) override;
  bool supports_checkpoint() const override { return true; }
  std::string checkpoint_signature() const override { return fluid_.checkpoint_signature(); }
  PetscErrorCode save_checkpoint(PetscViewer hdf5) override { return fluid_.save_checkpoint(hdf5); }
  PetscErrorCode load_checkpoint(PetscViewer hdf5) override { return fluid_.load_checkpoint(hdf5); }

 protected:
  // Reads the case's own options and sets the initial fields (rest by default).
  virtual PetscErrorCode initial_state() { return PETSC_SUCCESS; }
  virtual PetscErrorCode finish_case(PetscReal t) { return PETSC_SUCCESS; }

  // Collective. After grid_.set_ownership_ranges (a coupled scene's load balance): the fluid's
  // fields on the new layout (flow::Fluid::repartition) and the snapshot velocity re-created.
  PetscErrorCode repartition_fluid();

  // Values of a global Vec of `dm` along `axis` through the point with the other two indices
  // of `at`, on every rank (each point is owned by exactly one rank and summed in).
  PetscErrorCode line_values(DM dm, Vec v, int axis, flow::Index at,
                             std::vector<PetscReal> *values) const;

  RunContext ctx_;
  grid::Grid grid_;
  flow::Fluid fluid_;
  io::FieldWriter writer_;
  Vec cell_velocity_ = nullptr;  // on fluid_.vector_dm(), for snapshots
};

}  // namespace talus::scene
