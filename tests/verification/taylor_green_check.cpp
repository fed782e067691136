// Taylor-Green vortex: error against the exact solution on 16^2, 32^2 and 64^2 cells (runs
// case.taylor_green_n16/_n32/_n64 in tests/cases/flow.cmake, each to t = 1 s with CFL 0.5, so
// dt shrinks with h and the time error converges with the space error). Asserts an observed
// order >= 1.8 between successive resolutions, RMS and max norms, and prints the error table.
// The same with -flow_viscous implicit (Crank-Nicolson, case.taylor_green_implicit_n*):
// measured orders 1.99 and 2.00.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "test_support.hpp"

namespace {

void expect_second_order(const std::string &prefix) {
  const std::string root = talus::test::case_output_dir();
  std::vector<double> h, rms, max;
  for (const char *n : {"16", "32", "64"}) {
    auto table = talus::test::read_csv(root + "/" + prefix + n + "/taylor_green_error.csv");
    h.push_back(table["h"].at(0));
    rms.push_back(table["error_rms"].at(0));
    max.push_back(table["error_max"].at(0));
  }
  std::printf("%s*\n%10s %12s %8s %12s %8s\n", prefix.c_str(), "h", "RMS error", "order",
              "max error", "order");
  for (std::size_t n = 0; n < h.size(); ++n) {
    if (n == 0) {
      std::printf("%10.5f %12.4e %8s %12.4e %8s\n", h[n], rms[n], "-", max[n], "-");
      continue;
    }
    const double ratio = std::log(h[n - 1] / h[n]);
    const double order_rms = std::log(rms[n - 1] / rms[n]) / ratio;
    const double order_max = std::log(max[n - 1] / max[n]) / ratio;
    std::printf("%10.5f %12.4e %8.3f %12.4e %8.3f\n", h[n], rms[n], order_rms, max[n], order_max);
    EXPECT_GE(order_rms, 1.8);
    EXPECT_GE(order_max, 1.8);
  }
}

}  // namespace

TEST(TaylorGreen, SecondOrderConvergence) { expect_second_order("taylor_green_n"); }

TEST(TaylorGreen, ImplicitViscositySecondOrder) { expect_second_order("taylor_green_implicit_n"); }
