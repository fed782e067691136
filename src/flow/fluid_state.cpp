// The fluid's state kept in memory and put back, for a step taken again with other exchange
// fields (include/talus/flow/fluid.hpp, keep_state). What is kept is what a checkpoint holds
// (checkpoint_fields and the counters a step reads: the step count, the last step, whether the
// fraction and the exchange are on), so the step retaken from it is the same step; the
// diagnostics are recomputed by every step. The copies are made once per layout; a step
// keeps and restores without allocating or communicating. Covered by
// tests/mpi/flow_state_test.cpp.
#include "talus/flow/fluid.hpp"

namespace talus::flow {

Fluid::KeptState::~KeptState() {
  for (Vec &v : fields) (void)VecDestroy(&v);
}

PetscErrorCode Fluid::keep_state() {
  PetscFunctionBeginUser;
  const CheckpointFields fields = checkpoint_fields();
  // Copies made for another layout (before a repartition) are made again. A layout holds every
  // rank's range, so the ranks agree on it without a reduction.
  bool same = kept_.fields[0] != nullptr;
  for (std::size_t k = 0; same && k < fields.size(); ++k) {
    PetscLayout kept, present;
    PetscBool congruent;
    PetscCall(VecGetLayout(kept_.fields[k], &kept));
    PetscCall(VecGetLayout(fields[k].second, &present));
    PetscCall(PetscLayoutCompare(kept, present, &congruent));
    same = congruent;
  }
  if (!same) {
    for (std::size_t k = 0; k < fields.size(); ++k) {
      PetscCall(VecDestroy(&kept_.fields[k]));
      PetscCall(VecDuplicate(fields[k].second, &kept_.fields[k]));
    }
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
  // The present Vecs: a step swaps rhs and rhs_old.
  const CheckpointFields fields = checkpoint_fields();
  PetscCheck(kept_.fields[0], grid_->comm(), PETSC_ERR_ORDER,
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
