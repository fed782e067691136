// A DMDA field moved to a new layout through the natural order (see
// include/talus/parallel/field_transfer.hpp).
#include "talus/parallel/field_transfer.hpp"

#include "talus/core/log.hpp"

namespace talus::parallel {

PetscErrorCode transfer_field(Vec from, Vec to) {
  DM old_dm, new_dm;
  Vec old_natural = nullptr, new_natural = nullptr;
  IS owned = nullptr;
  VecScatter scatter = nullptr;
  PetscInt size_from, size_to, start, end;
  PetscLogEvent event;
  PetscFunctionBeginUser;
  PetscCall(log::event("FieldTransfer", &event));
  PetscCall(PetscLogEventBegin(event, 0, 0, 0, 0));
  PetscCall(VecGetDM(from, &old_dm));
  PetscCall(VecGetDM(to, &new_dm));
  PetscCall(VecGetSize(from, &size_from));
  PetscCall(VecGetSize(to, &size_to));
  PetscCheck(old_dm && new_dm && size_from == size_to, PetscObjectComm((PetscObject)from),
             PETSC_ERR_ARG_INCOMP,
             "transfer_field needs two DMDA vectors of the same size (%" PetscInt_FMT " and %" PetscInt_FMT ")",
             size_from, size_to);
  PetscCall(DMDACreateNaturalVector(old_dm, &old_natural));
  PetscCall(DMDAGlobalToNaturalBegin(old_dm, from, INSERT_VALUES, old_natural));
  PetscCall(DMDAGlobalToNaturalEnd(old_dm, from, INSERT_VALUES, old_natural));
  PetscCall(DMDACreateNaturalVector(new_dm, &new_natural));
  // Each rank fetches the natural-order entries it owns in the new split.
  PetscCall(VecGetOwnershipRange(new_natural, &start, &end));
  PetscCall(ISCreateStride(PETSC_COMM_SELF, end - start, start, 1, &owned));
  PetscCall(VecScatterCreate(old_natural, owned, new_natural, owned, &scatter));
  PetscCall(VecScatterBegin(scatter, old_natural, new_natural, INSERT_VALUES, SCATTER_FORWARD));
  PetscCall(VecScatterEnd(scatter, old_natural, new_natural, INSERT_VALUES, SCATTER_FORWARD));
  PetscCall(DMDANaturalToGlobalBegin(new_dm, new_natural, INSERT_VALUES, to));
  PetscCall(DMDANaturalToGlobalEnd(new_dm, new_natural, INSERT_VALUES, to));
  PetscCall(VecScatterDestroy(&scatter));
  PetscCall(ISDestroy(&owned));
  PetscCall(VecDestroy(&new_natural));
  PetscCall(VecDestroy(&old_natural));
  PetscCall(PetscLogEventEnd(event, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

}  // namespace talus::parallel
