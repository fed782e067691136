// Moving a DMDA field to a new parallel layout of the same grid: what a re-balance of a coupled
// scene does to every fluid field when the grid's ownership ranges change (balance.hpp,
// flow::Fluid::repartition). No rank gathers the field: the values go through PETSc's natural
// (lexicographic) order, which does not depend on the layout,
//   old global --DMDAGlobalToNatural (old DMDA)--> natural, old split
//               --VecScatter (identity indices, new split)--> natural, new split
//               --DMDANaturalToGlobal (new DMDA)--> new global,
// so every value lands on its new owner unchanged (bit for bit).
// Covered by tests/mpi/parallel_balance_test.cpp (FieldTransfer.*).
#pragma once
#include <petscdmda.h>

#include "talus/core/petsc_compat.hpp"

namespace talus::parallel {

// Collective. `from` and `to` are global Vecs of two DMDAs (VecGetDM) with the same sizes and
// dof and any ownership ranges; `to` gets the values of `from`.
PetscErrorCode transfer_field(Vec from, Vec to);

}  // namespace talus::parallel
