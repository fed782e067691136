// Check of a coupled run re-balanced during the run (tests/cases/parallel.cmake,
// coupled_rebalance; include/talus/scene/coupled_box.hpp, "Balance"). TALUS_OUTPUT is the
// re-balanced run, TALUS_REFERENCE the same run without -dem_balance_axis (which measures the
// imbalance at the same steps). The counts and the step-by-step agreement of energies and fluid
// forces are RestartCheck.OtherRanks' (restart_check.cpp), run on the same pair.
//  - CoupledBalanceCheck.LowersTheImbalance: the work max/mean of the new split, measured at the
//    last check, is below the reference's at that check (whose split the re-balanced run had
//    until then); the values are printed.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>

#include "test_support.hpp"

TEST(CoupledBalanceCheck, LowersTheImbalance) {
  const auto run = talus::test::read_last_series(talus::test::case_output_dir());
  const char *ref_dir = std::getenv("TALUS_REFERENCE");
  ASSERT_NE(ref_dir, nullptr) << "TALUS_REFERENCE is not set: run this check through ctest";
  const auto ref = talus::test::read_last_series(ref_dir);
  const double balanced = run.at("work_imbalance").back(), plain = ref.at("work_imbalance").back();
  const double at_setup = ref.at("work_imbalance").front();
  std::printf("work max/mean: %.4f at set-up, %.4f at the last check without re-balancing, %.4f "
              "with\n", at_setup, plain, balanced);
  EXPECT_GT(plain, at_setup);  // the drop made the even split uneven
  EXPECT_LT(balanced, plain);
}
