// Shared by the parallel pour tests (parallel_dem_exchange_test.cpp with a test contact law,
// parallel_dem_system_test.cpp with the DEM system): the box they pour into, the per-step
// series they record, and the comparison of a run on every rank with the same run on rank 0
// alone (body count every step, momentum and kinetic energy to 1e-10 relative).
#pragma once
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <vector>

#include "talus/parallel/decomposition.hpp"

namespace talus::test {

// The 0.8 x 0.4 x 0.5 m box, periodic in x or closed, split on 16 x 8 x 10 cells.
inline PetscErrorCode setup_pour_box(MPI_Comm comm, bool periodic_x, parallel::Decomposition *dec) {
  return dec->setup_box(comm, dem::Vec3::Zero(), dem::Vec3(0.8, 0.4, 0.5), {periodic_x, false, false},
                        {}, {16, 8, 10});
}

struct PourSeries {
  std::vector<double> px, py, pz, energy;
  std::vector<long long> count;
  int rebuilds = 0;
  // Collective: appends the global momentum, kinetic energy and body count of this step from
  // this rank's sums.
  void record(MPI_Comm comm, const double momentum[3], double kinetic_energy, long long bodies) {
    double local[5] = {momentum[0], momentum[1], momentum[2], kinetic_energy, (double)bodies}, global[5];
    MPI_Allreduce(local, global, 5, MPI_DOUBLE, MPI_SUM, comm);
    px.push_back(global[0]), py.push_back(global[1]), pz.push_back(global[2]);
    energy.push_back(global[3]);
    count.push_back(static_cast<long long>(global[4]));
  }
};

using PourRun = std::function<PetscErrorCode(MPI_Comm comm, bool periodic_x, int steps, PourSeries *)>;

// Runs `pour` on rank 0 alone, then on every rank of PETSC_COMM_WORLD, and expects the same
// body count every step, at least `min_rebuilds` halo rebuilds, and momentum (relative to
// sum |p_d|) and kinetic energy equal to 1e-10 relative.
inline void expect_matches_one_rank(const PourRun &pour, bool periodic_x, int steps, long long bodies,
                                    int min_rebuilds) {
  PetscMPIInt rank;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  PourSeries serial, run;
  if (rank == 0) {
    ASSERT_EQ(pour(MPI_COMM_SELF, periodic_x, steps, &serial), 0);
  }
  ASSERT_EQ(pour(PETSC_COMM_WORLD, periodic_x, steps, &run), 0);
  EXPECT_GE(run.rebuilds, min_rebuilds);
  if (rank != 0) return;
  double worst = 0;
  for (int k = 0; k < steps; ++k) {
    ASSERT_EQ(run.count[k], bodies) << "at step " << k + 1;
    const double scale = std::abs(serial.px[k]) + std::abs(serial.py[k]) + std::abs(serial.pz[k]);
    for (auto [a, b] : {std::pair{run.px[k], serial.px[k]}, {run.py[k], serial.py[k]}, {run.pz[k], serial.pz[k]}})
      worst = std::max(worst, std::abs(a - b) / scale);
    worst = std::max(worst, std::abs(run.energy[k] - serial.energy[k]) / serial.energy[k]);
  }
  EXPECT_LT(worst, 1e-10) << "largest relative difference of momentum or kinetic energy";
  std::printf("pour (periodic x: %d): %d rebuilds, largest relative difference to the 1-rank run over "
              "%d steps: %.2e\n",
              (int)periodic_x, run.rebuilds, steps, worst);
}

}  // namespace talus::test
