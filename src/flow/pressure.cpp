// Pressure Poisson matrix and KSP (see include/talus/flow/pressure.hpp).
#include "talus/flow/pressure.hpp"

#include <string>

// PetscObjectStateGet (the density change detection) is declared only here in PETSc 3.18.
#include <petsc/private/petscimpl.h>

#include "talus/core/log.hpp"
#include "talus/core/options.hpp"
#include "talus/flow/stencil.hpp"

namespace talus::flow {

namespace {

// Multigrid levels every rank's part of every axis can coarsen to (each coarsening halves it and
// must leave at least 2 cells), up to `most`; 1 when some axis is flat (PETSc 3.18 coarsens a
// one-cell axis too, which fails).
PetscInt multigrid_levels(const grid::Grid &grid, PetscInt most) {
  PetscInt procs[3];
  const PetscInt *ranges[3];
  DMDAGetInfo(grid.cell_dm(), nullptr, nullptr, nullptr, nullptr, &procs[0], &procs[1],
              &procs[2], nullptr, nullptr, nullptr, nullptr, nullptr, nullptr);
  DMDAGetOwnershipRanges(grid.cell_dm(), &ranges[0], &ranges[1], &ranges[2]);
  for (int d = 0; d < 3; ++d)
    if (grid.flat(d)) return 1;
  PetscInt levels = 1;
  while (levels < most) {
    const PetscInt factor = PetscInt(1) << levels;  // coarsening of one more level
    bool ok = true;
    for (int d = 0; d < 3; ++d)
      for (PetscInt r = 0; r < procs[d]; ++r)
        ok = ok && ranges[d][r] % factor == 0 && ranges[d][r] / factor >= 2;
    if (!ok) break;
    ++levels;
  }
  return levels;
}

// Geometric multigrid on the DMDA hierarchy as options/solvers/pressure_mg.opts states it:
// Galerkin coarse operators, Chebyshev/Jacobi smoothing, redundant LU on the coarsest grid.
PetscErrorCode set_multigrid(KSP ksp, PetscInt levels) {
  PC pc;
  PetscFunctionBeginUser;
  PetscCall(KSPGetPC(ksp, &pc));
  PetscCall(PCSetType(pc, PCMG));
  PetscCall(PCMGSetLevels(pc, levels, nullptr));
  PetscCall(PCMGSetGalerkin(pc, PC_MG_GALERKIN_BOTH));
  for (PetscInt l = 1; l < levels; ++l) {
    KSP smoother;
    PC smoother_pc;
    PetscCall(PCMGGetSmoother(pc, l, &smoother));
    PetscCall(KSPSetType(smoother, KSPCHEBYSHEV));
    PetscCall(KSPGetPC(smoother, &smoother_pc));
    PetscCall(PCSetType(smoother_pc, PCJACOBI));
  }
  KSP coarse;
  PC coarse_pc;
  PetscCall(PCMGGetCoarseSolve(pc, &coarse));
  PetscCall(KSPGetPC(coarse, &coarse_pc));
  PetscCall(PCSetType(coarse_pc, PCREDUNDANT));
  // With no side fixing the pressure the coarsest operator is singular too (constants), and
  // its LU can meet a zero pivot (DIVERGED_PC_FAILED in a closed box): a shifted pivot keeps
  // it a good preconditioner while CG works in the range (the null space is removed).
  PetscCall(PCFactorSetShiftType(coarse_pc, MAT_SHIFT_NONZERO));
  PetscFunctionReturn(PETSC_SUCCESS);
}

}  // namespace

PressureSolver::~PressureSolver() { (void)destroy(); }

PetscErrorCode PressureSolver::destroy() {
  PetscFunctionBeginUser;
  PetscCall(MatNullSpaceDestroy(&null_space_));
  PetscCall(KSPDestroy(&ksp_));
  PetscCall(MatDestroy(&A_));
  PetscCall(DMDestroy(&dm_));
  // The next update() assembles again, whatever the coefficients' stamps.
  rho_stamp_ = eps_stamp_ = drag_stamp_ = VecStamp{};
  drag_dt_ = -1.0;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode PressureSolver::setup(const grid::Grid &grid) {
  DMBoundaryType type[3];
  PetscInt procs[3];
  const PetscInt *ranges[3];
  PetscFunctionBeginUser;
  PetscCall(destroy());
  grid_ = &grid;
  PetscCall(log::event("FluidPressSetup", &setup_event_));
  PetscCall(log::event("FluidPressure", &solve_event_));
  PetscCall(DMDAGetInfo(grid.cell_dm(), nullptr, nullptr, nullptr, nullptr, &procs[0], &procs[1],
                        &procs[2], nullptr, nullptr, &type[0], &type[1], &type[2], nullptr));
  PetscCall(DMDAGetOwnershipRanges(grid.cell_dm(), &ranges[0], &ranges[1], &ranges[2]));
  const auto &n = grid.cells();
  PetscCall(DMDACreate3d(grid.comm(), type[0], type[1], type[2], DMDA_STENCIL_STAR, n[0], n[1],
                         n[2], procs[0], procs[1], procs[2], 1, 1, ranges[0], ranges[1],
                         ranges[2], &dm_));
  PetscCall(DMSetUp(dm_));
  // Cell-centred coarsening (n -> n/2) for geometric multigrid; a flat axis stays one cell.
  PetscCall(DMDASetInterpolationType(dm_, DMDA_Q0));
  PetscCall(DMDASetRefinementFactor(dm_, grid.flat(0) ? 1 : 2, grid.flat(1) ? 1 : 2,
                                    grid.flat(2) ? 1 : 2));
  PetscCall(DMCreateMatrix(dm_, &A_));
  PetscCall(MatSetOption(A_, MAT_SYMMETRIC, PETSC_TRUE));
  if (!grid.pressure_fixed()) {
    PetscCall(MatNullSpaceCreate(grid.comm(), PETSC_TRUE, 0, nullptr, &null_space_));
    PetscCall(MatSetNullSpace(A_, null_space_));
  }
  PetscCall(KSPCreate(grid.comm(), &ksp_));
  PetscCall(KSPSetOptionsPrefix(ksp_, "pressure_"));
  PetscCall(KSPSetDM(ksp_, dm_));
  PetscCall(KSPSetDMActive(ksp_, PETSC_FALSE));
  PetscCall(KSPSetType(ksp_, KSPCG));
  PetscCall(KSPSetNormType(ksp_, KSP_NORM_UNPRECONDITIONED));
  PetscCall(KSPSetTolerances(ksp_, 1e-9, 1e-50, PETSC_DEFAULT, 500));
  PetscCall(KSPSetInitialGuessNonzero(ksp_, PETSC_TRUE));
  std::string choice = "auto";
  PetscOptionsBegin(grid.comm(), "", "Pressure Poisson solver", "");
  PetscCall(opt::choice(PetscOptionsObject, "-pressure_solver",
                        "Default preconditioner of the pressure KSP: auto (mg when every axis "
                        "coarsens 3 times, else boomeramg), boomeramg, mg; -pressure_pc_* "
                        "options override it",
                        {"auto", "boomeramg", "mg"}, choice, &choice));
  PetscOptionsEnd();
  const PetscInt levels = multigrid_levels(grid, 4);
  PetscCheck(choice != "mg" || levels >= 2, grid.comm(), PETSC_ERR_USER_INPUT,
             "Option -pressure_solver = mg needs a grid that coarsens at least once on every "
             "rank (no one-cell axis, an even number of at least 4 cells per rank along each "
             "axis); use -pressure_solver boomeramg or auto.");
  if (choice == "mg" || (choice == "auto" && levels >= 3)) {
    PetscCall(set_multigrid(ksp_, levels));
  } else {
    PC pc;
    PetscCall(KSPGetPC(ksp_, &pc));
    PetscCall(PCSetType(pc, PCHYPRE));
    PetscCall(PCHYPRESetType(pc, "boomeramg"));
  }
  PetscCall(KSPSetFromOptions(ksp_));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode VecStamp::of(Vec v, VecStamp *s) {
  PetscFunctionBeginUser;
  *s = VecStamp{};
  if (v) {
    PetscCall(PetscObjectGetId(reinterpret_cast<PetscObject>(v), &s->id));
    PetscCall(PetscObjectStateGet(reinterpret_cast<PetscObject>(v), &s->state));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode PressureSolver::update(const PoissonCoefficients &coefficients) {
  VecStamp rho, eps, drag;
  PetscFunctionBeginUser;
  PetscCall(VecStamp::of(coefficients.rho, &rho));
  PetscCall(VecStamp::of(coefficients.eps, &eps));
  PetscCall(VecStamp::of(coefficients.drag, &drag));
  const PetscReal drag_dt = coefficients.drag ? coefficients.dt : 0.0;
  if (rho == rho_stamp_ && eps == eps_stamp_ && drag == drag_stamp_ && drag_dt == drag_dt_)
    PetscFunctionReturn(PETSC_SUCCESS);
  PetscCall(PetscLogEventBegin(setup_event_, 0, 0, 0, 0));
  PetscCall(assemble(coefficients));
  PetscCall(KSPSetOperators(ksp_, A_, A_));
  PetscCall(KSPSetUp(ksp_));
  PetscCall(PetscLogEventEnd(setup_event_, 0, 0, 0, 0));
  rho_stamp_ = rho;
  eps_stamp_ = eps;
  drag_stamp_ = drag;
  drag_dt_ = drag_dt;
  ++rebuilds_;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode PressureSolver::assemble(const PoissonCoefficients &coefficients) {
  const grid::Grid &g = *grid_;
  DM cell = g.cell_dm();
  Vec rho_local, eps_local, drag_local = nullptr;
  FaceCoefficients face;
  Box cells;
  PetscFunctionBeginUser;
  PetscCall(DMGetLocalVector(cell, &rho_local));
  PetscCall(DMGetLocalVector(cell, &eps_local));
  PetscCall(g.scalar_to_local(coefficients.rho, rho_local, grid::ScalarBc::zero_gradient));
  PetscCall(g.scalar_to_local(coefficients.eps, eps_local, grid::ScalarBc::zero_gradient));
  PetscCall(DMDAVecGetArrayRead(cell, rho_local, &face.rho.a));
  PetscCall(DMDAVecGetArrayRead(cell, eps_local, &face.eps.a));
  if (coefficients.drag) {
    PetscCall(DMGetLocalVector(cell, &drag_local));
    PetscCall(g.scalar_to_local(coefficients.drag, drag_local, grid::ScalarBc::zero_gradient));
    PetscCall(DMDAVecGetArrayRead(cell, drag_local, &face.drag.a));
  }
  face.dt = coefficients.dt;
  PetscCall(owned_box(cell, &cells));
  PetscCall(MatZeroEntries(A_));
  PetscErrorCode ierr = PETSC_SUCCESS;
  for_each(cells, [&](const Index &q) {
    MatStencil row{}, cols[7]{};
    PetscScalar values[7];
    row.i = q[0];
    row.j = q[1];
    row.k = q[2];
    cols[0] = row;
    values[0] = 0.0;
    int n = 1;
    for (int d = 0; d < 3; ++d) {
      if (g.flat(d)) continue;  // the neighbours along a one-cell axis are the cell itself
      const PetscReal h2 = g.spacing()[d] * g.spacing()[d];
      for (int s = -1; s <= 1; s += 2) {
        const Index nb = shifted(q, d, s);
        // The face between q and nb; outside a non-periodic side its ghost cell repeats q.
        const PetscReal beta = face.mobility(s > 0 ? nb : q, d) / h2;
        const bool outside = !g.periodic(d) && (nb[d] < 0 || nb[d] >= g.cells()[d]);
        if (outside) {
          // Dirichlet phi = 0 on the face: ghost -phi_q over half a cell.
          if (g.boundary(2 * d + (s > 0)).fixes_pressure()) values[0] += 2.0 * beta;
          continue;
        }
        values[0] += beta;
        cols[n].i = nb[0];
        cols[n].j = nb[1];
        cols[n].k = nb[2];
        values[n] = -beta;
        ++n;
      }
    }
    if (!ierr) ierr = MatSetValuesStencil(A_, 1, &row, n, cols, values, ADD_VALUES);
  });
  PetscCall(ierr);
  if (drag_local) {
    PetscCall(DMDAVecRestoreArrayRead(cell, drag_local, &face.drag.a));
    PetscCall(DMRestoreLocalVector(cell, &drag_local));
  }
  PetscCall(DMDAVecRestoreArrayRead(cell, eps_local, &face.eps.a));
  PetscCall(DMDAVecRestoreArrayRead(cell, rho_local, &face.rho.a));
  PetscCall(DMRestoreLocalVector(cell, &eps_local));
  PetscCall(DMRestoreLocalVector(cell, &rho_local));
  PetscCall(MatAssemblyBegin(A_, MAT_FINAL_ASSEMBLY));
  PetscCall(MatAssemblyEnd(A_, MAT_FINAL_ASSEMBLY));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode PressureSolver::solve(Vec b, Vec phi, PetscInt step) {
  KSPConvergedReason reason;
  PetscReal residual;
  PetscFunctionBeginUser;
  PetscCall(PetscLogEventBegin(solve_event_, 0, 0, 0, 0));
  if (null_space_) PetscCall(MatNullSpaceRemove(null_space_, b));
  PetscCall(KSPSolve(ksp_, b, phi));
  PetscCall(KSPGetConvergedReason(ksp_, &reason));
  PetscCall(KSPGetIterationNumber(ksp_, &iterations_));
  PetscCall(KSPGetResidualNorm(ksp_, &residual));
  PetscCheck(reason > 0, grid_->comm(), PETSC_ERR_NOT_CONVERGED,
             "At step %" PetscInt_FMT " the pressure Poisson solve (field phi) diverged: %s after "
             "%" PetscInt_FMT " iterations, residual norm %g. Check the velocity for a blow-up "
             "(lower -cfl or -dt_max) or the solver settings (-pressure_ksp_*, -pressure_pc_*).",
             step, KSPConvergedReasons[reason], iterations_, (double)residual);
  if (null_space_) PetscCall(MatNullSpaceRemove(null_space_, phi));
  PetscCall(PetscLogEventEnd(solve_event_, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode PressureSolver::preconditioner(PCType *type) const {
  PC pc;
  PetscFunctionBeginUser;
  PetscCall(KSPGetPC(ksp_, &pc));
  PetscCall(PCGetType(pc, type));
  PetscFunctionReturn(PETSC_SUCCESS);
}

}  // namespace talus::flow
