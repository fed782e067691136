// The fluid's state kept in memory and put back, for a step taken again with other exchange
// fields (include/talus/flow/fluid.hpp, keep_state). What is kept is what a checkpoint holds
// (checkpoint_fields and the counters a step reads: the step count, the last step, whether the
// fraction and the exchange are on), so the step retaken from it is the same step; the
// diagnostics are recomputed by every step. Covered by tests/mpi/flow_state_test.cpp.
#include "talus/flow/fluid.hpp"

namespace talus::flow {

Fluid::KeptState::~KeptState() {
  for (Vec &v : fields) (void)VecDestroy(&v);
}

PetscErrorCode Fluid::keep_state() {
  PetscFunctionBeginUser;
  const auto fields = checkpoint_fields();
  // Copies made for another layout (before a repartition) are made again.
  bool same = kept_.fields.size() == fields.size();
  for (std::size_t k = 0; same && k < fields.size(); ++k) {
    PetscInt n_kept, n;
    PetscCall(VecGetLocalSize(kept_.fields[k], &n_kept));
    PetscCall(VecGetLocalSize(fields[k].second, &n));
    same = n_kept == n;
  }
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &same, 1, MPI_CXX_BOOL, MPI_LAND, grid_->comm()));
  if (!same) {
    for (Vec &v : kept_.fields) PetscCall(VecDestroy(&v));
    kept_.fields.assign(fields.size(), nullptr);
    for (std::size_t k = 0; k < fields.size(); ++k)
      PetscCall(VecDuplicate(fields[k].second, &kept_.fields[k]));
  }
  for (std::size_t k = 0; k < fields.size(); ++k)
    PetscCall(VecCopy(fields[k].second, kept_.fields[k]));
  kept_.step = step_;
  kept_.dt_prev = dt_prev_;
  kept_.porous = porous_;
  kept_.has_source = has_source_;
  kept_.has_drag = has_drag_;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Fluid::restore_state() {
  PetscFunctionBeginUser;
  const auto fields = checkpoint_fields();  // the present Vecs (a step swaps rhs and rhs_old)
  PetscCheck(kept_.fields.size() == fields.size(), grid_->comm(), PETSC_ERR_ORDER,
             "Fluid::restore_state needs a keep_state first");
  for (std::size_t k = 0; k < fields.size(); ++k)
    PetscCall(VecCopy(kept_.fields[k], fields[k].second));
  step_ = kept_.step;
  dt_prev_ = kept_.dt_prev;
  porous_ = kept_.porous;
  has_source_ = kept_.has_source;
  has_drag_ = kept_.has_drag;
  PetscFunctionReturn(PETSC_SUCCESS);
}

}  // namespace talus::flow
