// Checks of the parallel pour runs (tests/cases/parallel.cmake, scene src/scene/pour.cpp run
// with mpiexec -n N): each compares the outputs of a run (TALUS_OUTPUT) with those of a
// reference run (TALUS_REFERENCE).
//  - MatchesOneRank: a run on N ranks against the same run on one rank. Every step the body
//    count is the same; over the first TALUS_COMPARE_STEPS steps the total momentum (relative
//    to sum |p_d|) and the kinetic energy agree to 1e-10 relative (only the order of
//    floating-point sums differs), and the sphere-sphere and sphere-wall contact counts are
//    identical: every contact, walls included, is computed on exactly one rank.
//  - RestartIsBitIdentical: a run to T that wrote a checkpoint at T/2, against a run to T/2
//    continued with -restart to T on the same rank count: the time series (17 digits), the
//    XDMF collections, and transport.csv when there are outlets, are the same text and the final checkpoints hold the
//    same particle bits (/dem datasets).
//  - RestartOnOtherRanks: a run continued from the T/2 checkpoint on another rank count
//    against the uninterrupted run: the same body count every step, momentum and kinetic
//    energy within 1e-8 relative over the continued steps.
//  - PackingWithinNoise: the settled pour on 2 ranks against one rank, bulk packing fraction.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "hdf5_test_support.hpp"
#include "test_support.hpp"

namespace {

using Table = std::map<std::string, std::vector<double>>;

std::string reference_dir() {
  const char *d = std::getenv("TALUS_REFERENCE");
  return d ? d : "";
}

// Largest relative difference of momentum and kinetic energy over the rows of `run` whose
// step is in [first, last], matched to the reference rows by step.
double largest_difference(const Table &run, const Table &ref, double first, double last) {
  double worst = 0;
  const auto &step = ref.at("step");
  for (std::size_t k = 0; k < run.at("step").size(); ++k) {
    const double s = run.at("step")[k];
    if (s < first || s > last) continue;
    const std::size_t r = static_cast<std::size_t>(s - step[0]);
    EXPECT_EQ(step[r], s);
    double scale = 0;
    for (const char *c : {"momentum_x", "momentum_y", "momentum_z"}) scale += std::abs(ref.at(c)[r]);
    for (const char *c : {"momentum_x", "momentum_y", "momentum_z"})
      worst = std::max(worst, std::abs(run.at(c)[k] - ref.at(c)[r]) / scale);
    worst = std::max(worst, std::abs(run.at("kinetic_energy")[k] - ref.at("kinetic_energy")[r]) /
                                ref.at("kinetic_energy")[r]);
  }
  return worst;
}

// Raw bytes of a dataset (PETSc writes the particle words as doubles).
std::vector<double> dataset(const std::string &file, const std::string &name) {
  std::vector<hsize_t> dims;
  return talus::test::read_hdf5_dataset(file, name, &dims);
}

}  // namespace

TEST(ParallelPourCheck, MatchesOneRank) {
  const Table run = talus::test::read_last_series(talus::test::case_output_dir()),
              ref = talus::test::read_last_series(reference_dir());
  const char *steps_env = std::getenv("TALUS_COMPARE_STEPS");
  const double steps = steps_env ? std::atof(steps_env) : 300;
  ASSERT_EQ(run.at("step").size(), ref.at("step").size());
  for (std::size_t k = 0; k < ref.at("step").size(); ++k)
    ASSERT_EQ(run.at("bodies")[k], ref.at("bodies")[k]) << "at step " << ref.at("step")[k];
  double sphere_contacts = 0, wall_contacts = 0;
  for (std::size_t k = 0; k < ref.at("step").size() && ref.at("step")[k] <= steps; ++k) {
    EXPECT_EQ(run.at("sphere_contacts")[k], ref.at("sphere_contacts")[k]) << "at step " << k + 1;
    EXPECT_EQ(run.at("wall_contacts")[k], ref.at("wall_contacts")[k]) << "at step " << k + 1;
    sphere_contacts = std::max(sphere_contacts, ref.at("sphere_contacts")[k]);
    wall_contacts = std::max(wall_contacts, ref.at("wall_contacts")[k]);
  }
  // The comparison means something only if bodies touched each other and the walls.
  EXPECT_GT(sphere_contacts, 3);
  EXPECT_GT(wall_contacts, 0);
  const double worst = largest_difference(run, ref, 1, steps);
  EXPECT_LT(worst, 1e-10);
  std::printf("steps 1-%g: largest relative difference of momentum and kinetic energy to the "
              "one-rank run %.2e (up to %g sphere and %g wall contacts)\n",
              steps, worst, sphere_contacts, wall_contacts);
}

TEST(ParallelPourCheck, RestartIsBitIdentical) {
  const std::string run = talus::test::case_output_dir(), ref = reference_dir();
  EXPECT_EQ(talus::test::read_text_file(run + "/time_series.csv"),
            talus::test::read_text_file(ref + "/time_series.csv"));
  // The continued run's XDMF collections list the snapshots before the checkpoint too.
  for (const char *name : {"/spheres.xmf", "/bodies.xmf"})
    EXPECT_EQ(talus::test::read_text_file(run + name), talus::test::read_text_file(ref + name)) << name;
  // With outlets, the transport rate rows too (the interrupted run wrote those up to the
  // checkpoint, the continued run appended the rest).
  if (std::filesystem::exists(ref + "/transport.csv")) {
    EXPECT_EQ(talus::test::read_text_file(run + "/transport.csv"),
              talus::test::read_text_file(ref + "/transport.csv"));
  }
  for (const char *name : {"/dem/bodies", "/dem/history", "/dem/body_history_counts",
                           "/dem/rank_bodies", "/dem/rank_state", "/dem/counters"}) {
    const auto a = dataset(run + "/checkpoint.h5", name), b = dataset(ref + "/checkpoint.h5", name);
    ASSERT_EQ(a.size(), b.size()) << name;
    EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0) << name << " differs";
  }
  std::printf("bodies dataset: %zu words, identical\n", dataset(run + "/checkpoint.h5", "/dem/bodies").size());
}

TEST(ParallelPourCheck, RestartOnOtherRanks) {
  const Table run = talus::test::read_last_series(talus::test::case_output_dir()),
              ref = talus::test::read_last_series(reference_dir());
  const auto &step = run.at("step");
  ASSERT_FALSE(step.empty());
  for (std::size_t k = 0; k < step.size(); ++k)
    ASSERT_EQ(run.at("bodies")[k], ref.at("bodies")[static_cast<std::size_t>(step[k] - 1)]);
  const double worst = largest_difference(run, ref, step.front(), step.back());
  EXPECT_LT(worst, 1e-8);
  std::printf("continued steps %g-%g on another rank count: largest relative difference %.2e\n",
              step.front(), step.back(), worst);
}

// The 2400-sphere pour settled on 2 ranks against the one-rank run (pour_spheres): the same
// count, and bulk packing fractions within 0.01 of each other: the core holds ~900 spheres,
// and runs whose rounding differs (like runs with other seeds) scatter by a few 1e-3
// (LIGGGHTS on the same scene: 0.606-0.612, ../shared/peers/README.md).
TEST(ParallelPourCheck, PackingWithinNoise) {
  const Table run = talus::test::read_csv(talus::test::case_output_dir() + "/pour.csv");
  const Table ref = talus::test::read_csv(reference_dir() + "/pour.csv");
  EXPECT_EQ(run.at("count")[0], ref.at("count")[0]);
  EXPECT_GT(run.at("n_core")[0], 500);
  EXPECT_NEAR(run.at("phi_core")[0], ref.at("phi_core")[0], 0.01);
  std::printf("phi_core %.4f on %g ranks, %.4f on one rank (n_core %g, %g)\n", run.at("phi_core")[0],
              run.at("ranks")[0], ref.at("phi_core")[0], run.at("n_core")[0], ref.at("n_core")[0]);
}
