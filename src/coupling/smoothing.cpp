// Implicit-diffusion smoothing of exchange fields: see include/talus/coupling/smoothing.hpp.
#include "talus/coupling/smoothing.hpp"

#include <array>

#include "talus/core/log.hpp"
#include "talus/core/options.hpp"

namespace talus::coupling {

namespace {

// Assembles I - sum_d w_d D_d, D_d the second difference along axis d without the 1/h^2: per
// owned cell, -w_d for each neighbour along d that exists (wrap-around on periodic axes, none
// through a wall) and 1 + w_d for it on the diagonal. Axes with w_d = 0 are left out.
PetscErrorCode assemble_neighbour_operator(const CellLayout &layout,
                                           const std::array<PetscReal, 3> &w, Mat matrix) {
  PetscFunctionBeginUser;
  PetscCall(MatZeroEntries(matrix));
  PetscCall(layout.for_each_owned([&](PetscInt i, PetscInt j, PetscInt k) -> PetscErrorCode {
    PetscFunctionBeginUser;
    const PetscInt idx[3] = {i, j, k};
    MatStencil row{};
    row.i = i, row.j = j, row.k = k;
    MatStencil cols[7];
    PetscScalar vals[7];
    PetscInt nc = 0;
    PetscReal diag = 1.0;
    for (int d = 0; d < 3; ++d) {
      if (w[d] == 0.0) continue;
      for (int side : {-1, 1}) {
        const PetscInt q = idx[d] + side;
        if (!layout.periodic[d] && (q < 0 || q >= layout.cells[d])) continue;  // wall
        MatStencil col = row;
        (d == 0 ? col.i : d == 1 ? col.j : col.k) = q;
        cols[nc] = col;
        vals[nc++] = -w[d];
        diag += w[d];
      }
    }
    cols[nc] = row;
    vals[nc++] = diag;
    PetscCall(MatSetValuesStencil(matrix, 1, &row, nc, cols, vals, ADD_VALUES));
    PetscFunctionReturn(PETSC_SUCCESS);
  }));
  PetscCall(MatAssemblyBegin(matrix, MAT_FINAL_ASSEMBLY));
  PetscCall(MatAssemblyEnd(matrix, MAT_FINAL_ASSEMBLY));
  PetscFunctionReturn(PETSC_SUCCESS);
}

}  // namespace

Smoother::~Smoother() { (void)destroy(); }

PetscErrorCode Smoother::destroy() {
  PetscFunctionBeginUser;
  PetscCall(KSPDestroy(&ksp_));
  PetscCall(MatDestroy(&matrix_));
  PetscCall(VecDestroy(&rhs_));
  PetscCall(VecDestroy(&component_));
  PetscCall(VecDestroy(&scalar_));
  PetscCall(DMDestroy(&dm_));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Smoother::set_from_options(MPI_Comm comm) {
  PetscFunctionBeginUser;
  PetscOptionsBegin(comm, "", "Smoothing of the coupling's exchange fields", "");
  PetscCall(opt::real(PetscOptionsObject, "-coupling_smoothing_length",
                      "Diffusion length of the implicit smoothing of solid fraction and momentum "
                      "source (m; 0 = none; the Couette paper uses 2 d_s)",
                      0.0, &length_, opt::NonNegative));
  PetscOptionsEnd();
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Smoother::setup(const CellLayout &layout) {
  PetscFunctionBeginUser;
  PetscCall(destroy());
  if (!enabled()) PetscFunctionReturn(PETSC_SUCCESS);
  if (!event_) PetscCall(log::event("CplSmooth", &event_));
  MPI_Comm comm = PetscObjectComm((PetscObject)layout.dm);
  PetscInt m, n, p;
  DMBoundaryType bt[3];
  PetscCall(DMDAGetInfo(layout.dm, nullptr, nullptr, nullptr, nullptr, &m, &n, &p, nullptr, nullptr,
                        &bt[0], &bt[1], &bt[2], nullptr));
  const PetscInt *lx, *ly, *lz;
  PetscCall(DMDAGetOwnershipRanges(layout.dm, &lx, &ly, &lz));
  PetscCall(DMDACreate3d(comm, bt[0], bt[1], bt[2], DMDA_STENCIL_STAR, layout.cells[0],
                         layout.cells[1], layout.cells[2], m, n, p, 1, 1, lx, ly, lz, &dm_));
  PetscCall(DMSetUp(dm_));
  PetscCall(DMCreateMatrix(dm_, &matrix_));
  // Off-diagonal weight -l^2/h^2 per neighbour that exists; the diagonal gets +l^2/h^2 for each,
  // so every column sums to 1 (conservation).
  std::array<PetscReal, 3> c{};
  for (int d = 0; d < 3; ++d)
    c[d] = layout.flat(d) ? 0.0 : length_ * length_ / (layout.spacing[d] * layout.spacing[d]);
  PetscCall(assemble_neighbour_operator(layout, c, matrix_));

  PetscCall(KSPCreate(comm, &ksp_));
  PetscCall(KSPSetOptionsPrefix(ksp_, "coupling_smoothing_"));
  PetscCall(KSPSetOperators(ksp_, matrix_, matrix_));
  PetscCall(KSPSetType(ksp_, KSPCG));
  PC pc;
  PetscCall(KSPGetPC(ksp_, &pc));
  PetscCall(PCSetType(pc, PCJACOBI));
  PetscCall(KSPSetTolerances(ksp_, 1e-12, 1e-50, PETSC_DEFAULT, PETSC_DEFAULT));
  PetscCall(KSPSetInitialGuessNonzero(ksp_, PETSC_TRUE));
  PetscCall(KSPSetFromOptions(ksp_));
  PetscCall(DMCreateGlobalVector(dm_, &rhs_));
  PetscCall(VecDuplicate(rhs_, &component_));
  PetscCall(VecDuplicate(rhs_, &scalar_));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Smoother::axis_average(const CellLayout &layout, int axis, Mat *filter) const {
  PetscFunctionBeginUser;
  PetscCheck(dm_, PETSC_COMM_SELF, PETSC_ERR_ORDER, "Smoother::setup must come before axis_average");
  PetscCall(DMCreateMatrix(dm_, filter));
  std::array<PetscReal, 3> w{};
  if (!layout.flat(axis)) w[axis] = -0.25;
  PetscCall(assemble_neighbour_operator(layout, w, *filter));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Smoother::smooth(Vec field) {
  PetscFunctionBeginUser;
  if (!enabled()) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCheck(ksp_, PETSC_COMM_SELF, PETSC_ERR_ORDER, "Smoother::setup must come before smooth");
  PetscCall(PetscLogEventBegin(event_, 0, 0, 0, 0));
  // The field's vector belongs to the box-stencil cell DMDA; its layout is the star twin's.
  PetscCall(VecCopy(field, rhs_));
  PetscCall(VecCopy(field, component_));  // the unsmoothed field is a good first guess
  PetscCall(KSPSolve(ksp_, rhs_, component_));
  KSPConvergedReason reason;
  PetscCall(KSPGetConvergedReason(ksp_, &reason));
  PetscCheck(reason > 0, PetscObjectComm((PetscObject)ksp_), PETSC_ERR_NOT_CONVERGED,
             "The smoothing solve did not converge (reason %d); check -coupling_smoothing_ksp_*",
             (int)reason);
  PetscCall(KSPGetIterationNumber(ksp_, &iterations_));
  PetscCall(VecCopy(component_, field));
  PetscCall(PetscLogEventEnd(event_, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Smoother::smooth_components(Vec field, PetscInt ncomp) {
  PetscFunctionBeginUser;
  if (!enabled()) PetscFunctionReturn(PETSC_SUCCESS);
  Vec scalar = scalar_;
  for (PetscInt c = 0; c < ncomp; ++c) {
    PetscCall(VecStrideGather(field, c, scalar, INSERT_VALUES));
    PetscCall(smooth(scalar));
    PetscCall(VecStrideScatter(scalar, c, field, INSERT_VALUES));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

}  // namespace talus::coupling
