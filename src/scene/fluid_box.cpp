// The shared part of the pure-flow scenes (see include/talus/scene/fluid_box.hpp).
#include "talus/scene/fluid_box.hpp"

#include <cstdio>

namespace talus::scene {

FluidBox::~FluidBox() { VecDestroy(&cell_velocity_); }

PetscErrorCode FluidBox::setup(const RunContext &ctx) {
  PetscFunctionBeginUser;
  ctx_ = ctx;
  PetscCall(grid_.setup(ctx.comm));
  PetscCall(fluid_.setup(grid_));
  PetscCall(initial_state());
  PetscCall(fluid_.initialize());
  PetscCall(DMCreateGlobalVector(fluid_.vector_dm(), &cell_velocity_));
  PetscCall(writer_.setup(grid_.cell_dm(), grid_.origin(), grid_.spacing(), ctx.output_dir,
                          "fields"));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FluidBox::repartition_fluid() {
  PetscFunctionBeginUser;
  PetscCall(fluid_.repartition());
  // Made after initial_state(): absent when a coupled scene balances at set-up.
  if (cell_velocity_) {
    PetscCall(VecDestroy(&cell_velocity_));
    PetscCall(DMCreateGlobalVector(fluid_.vector_dm(), &cell_velocity_));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FluidBox::stable_step(StepLimit *limit) {
  PetscFunctionBeginUser;
  PetscCall(fluid_.stable_step(&limit->dt, &limit->reason));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FluidBox::step(PetscReal, PetscReal dt) {
  PetscFunctionBeginUser;
  PetscCall(fluid_.step(dt));
  PetscFunctionReturn(PETSC_SUCCESS);
}

std::vector<std::string> FluidBox::series_columns() const {
  return {"cfl", "poisson_its", "div_max", "kinetic_energy", "speed_max"};
}

PetscErrorCode FluidBox::series_values(std::vector<PetscReal> *values) {
  PetscReal speed = 0.0;
  PetscFunctionBeginUser;
  for (Vec u : fluid_.velocity()) {
    PetscReal s;
    PetscCall(VecNorm(u, NORM_INFINITY, &s));
    speed = PetscMax(speed, s);
  }
  *values = {fluid_.cfl(), static_cast<PetscReal>(fluid_.poisson_iterations()),
             fluid_.divergence_max(), fluid_.kinetic_energy(), speed};
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FluidBox::progress(std::string *line) {
  char buffer[128];
  PetscFunctionBeginUser;
  std::snprintf(buffer, sizeof buffer, "CFL %.3f  Poisson its %d  div %.1e", (double)fluid_.cfl(),
                (int)fluid_.poisson_iterations(), (double)fluid_.divergence_max());
  *line = buffer;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FluidBox::write_snapshot(PetscInt index, PetscReal t) {
  PetscFunctionBeginUser;
  PetscCall(fluid_.cell_velocity(cell_velocity_));
  std::vector<io::NamedField> fields{{"pressure", fluid_.pressure()},
                                     {"velocity", cell_velocity_},
                                     {"eddy_viscosity", fluid_.eddy_viscosity()}};
  if (fluid_.variable_density()) {
    fields.push_back({"density", fluid_.density()});
    fields.push_back({"viscosity", fluid_.viscosity()});
  }
  PetscCall(writer_.write(index, t, fields));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FluidBox::finish(PetscReal t) {
  PetscFunctionBeginUser;
  PetscCall(finish_case(t));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FluidBox::line_values(DM dm, Vec v, int axis, flow::Index at,
                                     std::vector<PetscReal> *values) const {
  flow::Box owned;
  flow::View a;
  PetscInt size[3];
  PetscFunctionBeginUser;
  PetscCall(DMDAGetInfo(dm, nullptr, &size[0], &size[1], &size[2], nullptr, nullptr, nullptr,
                        nullptr, nullptr, nullptr, nullptr, nullptr, nullptr));
  values->assign(size[axis], 0.0);
  PetscCall(flow::owned_box(dm, &owned));
  bool mine = true;
  for (int d = 0; d < 3; ++d)
    if (d != axis) mine = mine && at[d] >= owned.lo[d] && at[d] < owned.hi[d];
  PetscCall(DMDAVecGetArrayRead(dm, v, &a.a));
  if (mine) {
    for (PetscInt n = owned.lo[axis]; n < owned.hi[axis]; ++n) {
      at[axis] = n;
      (*values)[n] = PetscRealPart(a(at));
    }
  }
  PetscCall(DMDAVecRestoreArrayRead(dm, v, &a.a));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, values->data(), static_cast<int>(values->size()),
                             MPIU_REAL, MPI_SUM, grid_.comm()));
  PetscFunctionReturn(PETSC_SUCCESS);
}

}  // namespace talus::scene
