// Checks of the restarts of the flow and coupled scenes (tests/cases/restart.cmake; issue 4).
// TALUS_OUTPUT is the continued run's directory, TALUS_REFERENCE the uninterrupted run's.
//  - RestartCheck.BitIdentical: a run to T that wrote a checkpoint at step N, against a run
//    stopped at step N (-max_steps, which leaves a checkpoint) and continued with -restart on
//    the same rank count: every CSV file of the uninterrupted run (time series with 17 digits,
//    the scene's results) and every XDMF collection (the continued run's lists the snapshots
//    written before the checkpoint too) is the same text, and the final checkpoints hold the same bits in
//    every fluid field (/flow) and, with particles, every particle dataset (/dem).
//  - RestartCheck.OtherRanks: the run continued on another rank count against the uninterrupted
//    one, step by step over the continued steps: the same step count, times within 1e-9
//    relative (adaptive steps follow the largest speed), the same body counts, and the fluid
//    kinetic energy, the particles' kinetic energy and the fluid force on the particles (their
//    momentum change) within TALUS_RESTART_TOLERANCE relative (default 1e-8): they differ only
//    by the rounding of other partitions, in the Poisson and smoothing solves (relative
//    tolerances 1e-9 and 1e-12) and in parallel sums. Where collisions amplify that rounding
//    (a pour), TALUS_SCATTER names the uninterrupted run on the new rank count: each quantity
//    may then differ by up to 3 times as much as the two uninterrupted runs differ from each
//    other over the same steps (plus the tolerance).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "hdf5_test_support.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using Table = std::map<std::string, std::vector<double>>;

std::string reference_dir() {
  const char *d = std::getenv("TALUS_REFERENCE");
  return d ? d : "";
}

// The datasets of Fluid::checkpoint_fields (src/flow/fluid_checkpoint.cpp) and of the particles
// (src/parallel/particle_checkpoint.cpp).
const char *const flow_datasets[] = {
    "u",        "v",         "w",       "rhs_old_u",      "rhs_old_v",
    "rhs_old_w", "pressure", "fluid_fraction", "fluid_fraction_old", "density",
    "viscosity", "eddy_viscosity", "effective_viscosity", "momentum_source", "drag_coefficient"};
const char *const dem_datasets[] = {"bodies", "history", "body_history_counts",
                                    "rank_bodies", "rank_state", "counters"};

void expect_same_dataset(const std::string &a, const std::string &b, const std::string &name) {
  std::vector<hsize_t> dims;
  const auto x = talus::test::read_hdf5_dataset(a, name, &dims);
  const auto y = talus::test::read_hdf5_dataset(b, name, &dims);
  ASSERT_EQ(x.size(), y.size()) << name;
  EXPECT_EQ(std::memcmp(x.data(), y.data(), x.size() * sizeof(double)), 0) << name << " differs";
}

}  // namespace

TEST(RestartCheck, BitIdentical) {
  const std::string run = talus::test::case_output_dir(), ref = reference_dir();
  int csv_files = 0, xdmf_files = 0;
  for (const auto &entry : fs::directory_iterator(ref)) {
    const auto extension = entry.path().extension();
    if (extension != ".csv" && extension != ".xmf") continue;
    const std::string name = entry.path().filename().string();
    EXPECT_EQ(talus::test::read_text_file(run + "/" + name), talus::test::read_text_file(entry.path().string()))
        << name << " differs";
    ++(extension == ".csv" ? csv_files : xdmf_files);
  }
  EXPECT_GE(csv_files, 1);
  const std::string a = run + "/checkpoint.h5", b = ref + "/checkpoint.h5";
  const bool fluid = talus::test::hdf5_has_dataset(b, "/flow");
  if (fluid)
    for (const char *name : flow_datasets) expect_same_dataset(a, b, std::string("/flow/") + name);
  const bool particles = talus::test::hdf5_has_dataset(b, "/dem");
  if (particles)
    for (const char *name : dem_datasets) expect_same_dataset(a, b, std::string("/dem/") + name);
  std::printf("%d CSV files, %d XDMF collections and %zu fluid%s datasets identical\n", csv_files,
              xdmf_files, fluid ? std::size(flow_datasets) : 0,
              particles ? " and particle" : "");
}

TEST(RestartCheck, OtherRanks) {
  const Table run = talus::test::read_last_series(talus::test::case_output_dir());
  const Table ref = talus::test::read_last_series(reference_dir());
  const char *env = std::getenv("TALUS_RESTART_TOLERANCE");
  const double tolerance = env ? std::atof(env) : 1e-8;
  const auto &step = run.at("step");
  ASSERT_FALSE(step.empty());
  const auto &ref_step = ref.at("step");
  ASSERT_EQ(step.back(), ref_step.back()) << "the continued run took another number of steps";
  const char *scatter_dir = std::getenv("TALUS_SCATTER");
  const Table scatter = scatter_dir ? talus::test::read_last_series(scatter_dir) : Table{};
  std::map<std::string, double> worst, worst_scatter;
  for (std::size_t k = 0; k < step.size(); ++k) {
    const std::size_t r = static_cast<std::size_t>(step[k] - ref_step.front());
    ASSERT_EQ(ref_step[r], step[k]);
    // Adaptive steps follow the largest speed, which differs by rounding.
    EXPECT_NEAR(run.at("t")[k], ref.at("t")[r], 1e-9 * ref.at("t")[r]) << "at step " << step[k];
    if (ref.count("bodies")) {
      ASSERT_EQ(run.at("bodies")[k], ref.at("bodies")[r]) << "at step " << step[k];
    }
    for (const char *c : {"kinetic_energy", "particle_ke", "fluid_force_x", "fluid_force_y", "fluid_force_z"}) {
      if (!ref.count(c)) continue;
      // Force components relative to the largest of them, energies to themselves.
      double scale = std::abs(ref.at(c)[r]);
      if (c[0] == 'f')
        scale = std::abs(ref.at("fluid_force_x")[r]) + std::abs(ref.at("fluid_force_y")[r]) +
                std::abs(ref.at("fluid_force_z")[r]);
      if (scale == 0) continue;
      worst[c] = std::max(worst[c], std::abs(run.at(c)[k] - ref.at(c)[r]) / scale);
      if (!scatter.empty())
        worst_scatter[c] = std::max(worst_scatter[c], std::abs(scatter.at(c)[r] - ref.at(c)[r]) / scale);
    }
  }
  ASSERT_FALSE(worst.empty());
  for (const auto &[c, w] : worst) {
    const double limit = tolerance + 3 * worst_scatter[c];
    EXPECT_LT(w, limit) << c;
    std::printf("steps %g-%g: %s largest relative difference %.2e (limit %.2e; uninterrupted runs "
                "on the two rank counts: %.2e)\n",
                step.front(), step.back(), c.c_str(), w, limit, worst_scatter[c]);
  }
}
