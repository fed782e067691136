// Moving fluid fields to a new parallel layout (include/talus/parallel/field_transfer.hpp,
// flow::Fluid::repartition): what a coupled scene's load balance does to the fluid
// (include/talus/parallel/balance.hpp). Run at 1, 2, 3 and 4 ranks by ctest (mpi.npN).
//  - FieldTransfer.ValuesLandOnTheirNewOwners: a cell field and a face field whose values name
//    their cell (i + 100 j + 10^4 k) arrive on the owners of a skewed split unchanged (exact);
//  - FluidRepartition.StepAfterMoveMatchesStepWithout: a lid-driven box stepped 5 times, then
//    one copy re-split and both stepped 5 more: right after the move every checkpointed field
//    is the same bit for bit (max difference 0); after the steps the velocities agree to
//    1e-10 of the lid speed (1 m/s) and the kinetic energies to 1e-10 relative: the new
//    partition's sums and preconditioner round differently (measured max |du| 8.8e-15 m/s,
//    |dp| 4.2e-12 Pa at 2 to 4 ranks; 0 on one rank, where the split cannot change).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "flow_test_support.hpp"
#include "talus/flow/stencil.hpp"
#include "talus/parallel/field_transfer.hpp"

namespace {

using talus::flow::Box;
using talus::flow::Index;
using talus::flow::View;
using talus::test::FluidOnGrid;
using talus::test::ScopedOptions;

// A split along the first axis PETSc divided (x when none is): the low ranks get 3 cells
// each, the last rank the rest; other axes keep theirs.
talus::grid::Grid::OwnershipRanges skewed_ranges(const talus::grid::Grid &grid) {
  PetscInt procs[3];
  const PetscInt *r[3];
  DMDAGetInfo(grid.cell_dm(), nullptr, nullptr, nullptr, nullptr, &procs[0], &procs[1], &procs[2],
              nullptr, nullptr, nullptr, nullptr, nullptr, nullptr);
  DMDAGetOwnershipRanges(grid.cell_dm(), &r[0], &r[1], &r[2]);
  talus::grid::Grid::OwnershipRanges ranges;
  for (int d = 0; d < 3; ++d) ranges[d].assign(r[d], r[d] + procs[d]);
  const int axis = procs[0] > 1 ? 0 : procs[1] > 1 ? 1 : procs[2] > 1 ? 2 : 0;
  auto &split = ranges[axis];
  const PetscInt n = grid.cells()[axis];
  std::fill(split.begin(), split.end(), 3);
  split.back() = n - 3 * static_cast<PetscInt>(split.size() - 1);
  return ranges;
}

PetscReal label(const Index &p) { return p[0] + 100.0 * p[1] + 1e4 * p[2]; }

PetscErrorCode fill_labels(DM dm, Vec v) {
  Box owned;
  View a;
  PetscFunctionBeginUser;
  PetscCall(talus::flow::owned_box(dm, &owned));
  PetscCall(DMDAVecGetArray(dm, v, &a.a));
  talus::flow::for_each(owned, [&](const Index &p) { a(p) = label(p); });
  PetscCall(DMDAVecRestoreArray(dm, v, &a.a));
  PetscFunctionReturn(PETSC_SUCCESS);
}

// Owned entries of v that differ from their label (0 when every value arrived).
PetscInt wrong_labels(DM dm, Vec v) {
  Box owned;
  View a;
  PetscInt wrong = 0;
  talus::flow::owned_box(dm, &owned);
  DMDAVecGetArrayRead(dm, v, &a.a);
  talus::flow::for_each(owned, [&](const Index &p) { wrong += a(p) != label(p); });
  DMDAVecRestoreArrayRead(dm, v, &a.a);
  MPI_Allreduce(MPI_IN_PLACE, &wrong, 1, MPIU_INT, MPI_SUM, PETSC_COMM_WORLD);
  return wrong;
}

TEST(FieldTransfer, ValuesLandOnTheirNewOwners) {
  ScopedOptions o{{"-grid_cells", "16,12,4"}, {"-domain_length", "1,0.75,0.25"}};
  talus::grid::Grid grid;
  ASSERT_EQ(grid.setup(PETSC_COMM_WORLD), 0);
  Vec cell_old, face_old, cell_new, face_new;
  ASSERT_EQ(DMCreateGlobalVector(grid.cell_dm(), &cell_old), 0);
  ASSERT_EQ(DMCreateGlobalVector(grid.face_dm(0), &face_old), 0);
  ASSERT_EQ(fill_labels(grid.cell_dm(), cell_old), 0);
  ASSERT_EQ(fill_labels(grid.face_dm(0), face_old), 0);
  ASSERT_EQ(grid.set_ownership_ranges(skewed_ranges(grid)), 0);
  ASSERT_EQ(DMCreateGlobalVector(grid.cell_dm(), &cell_new), 0);
  ASSERT_EQ(DMCreateGlobalVector(grid.face_dm(0), &face_new), 0);
  ASSERT_EQ(talus::parallel::transfer_field(cell_old, cell_new), 0);
  ASSERT_EQ(talus::parallel::transfer_field(face_old, face_new), 0);
  EXPECT_EQ(wrong_labels(grid.cell_dm(), cell_new), 0);
  EXPECT_EQ(wrong_labels(grid.face_dm(0), face_new), 0);
  for (Vec *v : {&cell_old, &face_old, &cell_new, &face_new}) VecDestroy(v);
}

// Largest |a - b| over the velocity components and the pressure, a on any layout (moved to b's).
struct Difference {
  PetscReal velocity = 0, pressure = 0;
};
Difference difference(const talus::flow::Fluid &a, const talus::flow::Fluid &b) {
  Difference d;
  std::vector<std::pair<Vec, Vec>> pairs;
  for (int c = 0; c < 3; ++c) pairs.emplace_back(a.velocity()[c], b.velocity()[c]);
  pairs.emplace_back(a.pressure(), b.pressure());
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    Vec moved;
    VecDuplicate(pairs[k].second, &moved);
    talus::parallel::transfer_field(pairs[k].first, moved);
    VecAXPY(moved, -1.0, pairs[k].second);
    PetscReal norm;
    VecNorm(moved, NORM_INFINITY, &norm);
    (k < 3 ? d.velocity : d.pressure) = std::max(k < 3 ? d.velocity : d.pressure, norm);
    VecDestroy(&moved);
  }
  return d;
}

TEST(FluidRepartition, StepAfterMoveMatchesStepWithout) {
  ScopedOptions o{{"-grid_cells", "16,12,4"},  {"-domain_length", "1,0.75,0.25"},
                  {"-bc_zmin", "periodic"},    {"-bc_zmax", "periodic"},
                  {"-bc_ymax_velocity", "1,0,0"}, {"-fluid_mu", "0.01"},
                  {"-flow_viscous", "implicit"}};
  FluidOnGrid kept, moved;
  ASSERT_EQ(kept.setup(PETSC_COMM_WORLD), 0);
  ASSERT_EQ(moved.setup(PETSC_COMM_WORLD), 0);
  for (FluidOnGrid *f : {&kept, &moved}) {
    ASSERT_EQ(f->fluid.initialize(), 0);
    for (int s = 0; s < 5; ++s) ASSERT_EQ(f->fluid.step(0.01), 0);
  }
  ASSERT_EQ(moved.grid.set_ownership_ranges(skewed_ranges(moved.grid)), 0);
  ASSERT_EQ(moved.fluid.repartition(), 0);
  const Difference at_move = difference(kept.fluid, moved.fluid);
  EXPECT_EQ(at_move.velocity, 0.0);
  EXPECT_EQ(at_move.pressure, 0.0);
  for (FluidOnGrid *f : {&kept, &moved})
    for (int s = 0; s < 5; ++s) ASSERT_EQ(f->fluid.step(0.01), 0);
  const Difference after = difference(kept.fluid, moved.fluid);
  PetscPrintf(PETSC_COMM_WORLD, "FluidRepartition: after 5 steps max |du| %.3e m/s, |dp| %.3e Pa\n",
              (double)after.velocity, (double)after.pressure);
  EXPECT_LT(after.velocity, 1e-10);
  EXPECT_NEAR(kept.fluid.kinetic_energy(), moved.fluid.kinetic_energy(), 1e-10 * kept.fluid.kinetic_energy());
}

}  // namespace
