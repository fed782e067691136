// Checks of the `impact` cases (cases/verification/impact/*.opts, registered in
// tests/cases/dem.cmake): the particle-impact benchmarks of Chung & Ooi (2011), with both
// contact laws, against the independent references of impact_reference.hpp.
// The parameters below are the commonly cited values of Chung & Ooi's tests (the paper is not
// at hand: they are restated here, not read from the code under test):
//  - Test 4, Al-oxide sphere on a rigid wall: R 2.5 mm, E 380 GPa, nu 0.23, rho 4000 kg/m^3,
//    |v| 3.9 m/s at incident angles 0-85 deg, mu 0.092, e 0.98;
//  - Test 5, Al-alloy sphere on a rigid wall: R 0.1 m, E 70 GPa, nu 0.33, rho 2700 kg/m^3,
//    normal speed 0.2 m/s and tangential speeds 0.2 tan(theta), mu 0.1; elastic (e = 1, the
//    setting of Maw, Barber & Fawcett's theory);
//  - the same sphere on the wall head-on at 0.2 m/s with a varying initial spin;
//  - the sphere-sphere oblique tests: the same Al-alloy sphere on a resting identical sphere,
//    normal speed 0.2 m/s, varying tangential speed, or no tangential speed and a varying
//    initial spin of the projectile.
// Linear spring-dashpot runs use eq. (9) with the reference force e_n = 10 N (the default) and
// the dashpot from the set restitution, h = -ln e / sqrt(pi^2 + ln^2 e), or the papers'
// h = 0.11 (-dem_linear_spring_dashpot_damping dashpot_h).
// What is checked, row by row of impact.csv:
//  - normal restitution -v_n,out / v_n,in: the set e within 1 % (Hertz-Mindlin); for the
//    linear law the damped oscillator's exp(-c t_c / 2m*) within 1 %, and its contact time
//    pi / sqrt(k/m* - (c/2m*)^2) within 1 %; on a sphere target, whose line of centres turns
//    during an oblique contact, the RK4 rebound within 1 %;
//  - normal incidence: Hertz's elastic duration, overlap and force within 1 % (1.5 % with
//    e = 0.98, whose damping lowers the peak by 0.9 %), and the RK4 solution within 1 %;
//  - gross sliding (incident slip |v_t - R w| / |v_n| > 1.05 (1 + 1/kappa) mu (1 + e),
//    kappa = 2/5): Coulomb impulse theory for v_t and the change of spin within 1 %;
//  - every oblique row, sticking and transition included: the RK4 solution of the contact
//    equations within 1 % of the incident speed (v_t and R omega); at least two rows stuck
//    over a quarter of their contact or more, and at least a few in gross sliding.
// The normalised columns of Maw et al. are printed: psi_1 = 2(1-nu)/(mu(2-nu)) * incident slip
// / |v_n,in| and psi_2 the same for the contact point at rebound; the check also writes them
// with the reference to impact_reference.csv for tools/plot_impact_rebound.py.
// The snapshots of the Test 4 case are read back too (every particle field present).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "hdf5_test_support.hpp"
#include "impact_reference.hpp"
#include "test_support.hpp"

namespace {

using impact_reference::Body;
using impact_reference::Impact;
using impact_reference::Law;
using impact_reference::Result;

enum class Model { hertz_mindlin, linear };

struct ImpactSetup {
  Model model;
  bool sphere_target;
  double R, E, nu, rho, mu, e;
  double h = -1;  // linear: the papers' h, or < 0 for the one giving e
  double reference_force = 10.0;

  Body body() const {
    const double m = rho * 4.0 / 3.0 * M_PI * R * R * R;
    return {R, m, 0.4 * m * R * R};
  }
  double m_star() const { return sphere_target ? body().m / 2 : body().m; }
  double R_star() const { return sphere_target ? R / 2 : R; }
  // 1/E* = sum (1 - nu^2)/E over the deformable bodies; Mindlin's 1/G* = sum (2 - nu)/G.
  double E_star() const { return E / (1 - nu * nu) / (sphere_target ? 2 : 1); }
  double G_star() const { return E / (2 * (1 + nu)) / (2 - nu) / (sphere_target ? 2 : 1); }
  double damping_ratio() const {
    if (h >= 0) return h;
    const double l = std::log(e);
    return -l / std::sqrt(M_PI * M_PI + l * l);
  }
  Law law() const {
    Law l;
    l.mu = mu;
    if (model == Model::hertz_mindlin) {
      l.hertz = true;
      l.E_star = E_star();
      l.G_star = G_star();
      l.beta = impact_reference::beta_of(e);
      return l;
    }
    // Eq. (9) is the secant of Hertz's F = 4/3 E* sqrt(R*) d^(3/2) at F = e_n,
    // k_n = (16/9 E*^2 R* e_n)^(1/3) (E/(1 - nu^2) = 2 E* for two spheres of one material;
    // the rigid wall's E* = E/(1 - nu^2)); eqs. (10) and (11).
    l.hertz = false;
    l.kn = std::cbrt(16.0 / 9.0 * E_star() * E_star() * R_star() * reference_force);
    l.ks = l.kn / (2 * (1 + nu));
    l.cn = 2 * damping_ratio() * std::sqrt(m_star() * l.kn);
    l.cs = l.cn * std::sqrt(l.ks / l.kn);
    return l;
  }
};

// Al oxide, Test 4; Al alloy, Test 5 and the sphere-sphere tests.
ImpactSetup alumina(Model model) { return {model, false, 2.5e-3, 3.8e11, 0.23, 4000, 0.092, 0.98}; }
ImpactSetup aluminium(Model model, bool sphere_target) {
  return {model, sphere_target, 0.1, 7.0e10, 0.33, 2700, 0.1, 1.0};
}

// impact.csv; a case without -impact_spin has no omega_in column: its spins are zero.
std::map<std::string, std::vector<double>> table() {
  auto t = talus::test::read_csv(talus::test::case_output_dir() + "/impact.csv");
  if (!t.count("omega_in")) t["omega_in"].assign(t["angle_deg"].size(), 0.0);
  return t;
}

// Hertz's elastic values and the damped RK4 solution at normal incidence (row 0).
void check_normal_impact(const ImpactSetup &s, double hertz_tolerance) {
  auto t = table();
  ASSERT_EQ(t["angle_deg"][0], 0.0);
  ASSERT_EQ(t["omega_in"][0], 0.0);
  const double v = -t["vn_in"][0];
  const Result ref = Impact(s.law(), s.body(), s.sphere_target).run(-v, 0.0, 0.0);
  EXPECT_NEAR(t["contact_time"][0] / ref.contact_time, 1.0, 0.01);
  EXPECT_NEAR(t["max_overlap"][0] / ref.max_overlap, 1.0, 0.01);
  EXPECT_NEAR(t["max_normal_force"][0] / ref.max_force, 1.0, 0.01);
  std::printf("normal impact / damped RK4: duration %.5f overlap %.5f force %.5f\n",
              t["contact_time"][0] / ref.contact_time, t["max_overlap"][0] / ref.max_overlap,
              t["max_normal_force"][0] / ref.max_force);
  const double m = s.m_star(), R = s.R_star(), E_star = s.E_star();
  if (s.model == Model::hertz_mindlin) {
    const double tH = impact_reference::hertz_time(m, R, E_star, v);
    const double dH = std::pow(15.0 * m * v * v / (16.0 * E_star * std::sqrt(R)), 0.4);
    const double fH = 4.0 / 3.0 * E_star * std::sqrt(R) * std::pow(dH, 1.5);
    EXPECT_NEAR(t["contact_time"][0] / tH, 1.0, hertz_tolerance);
    EXPECT_NEAR(t["max_overlap"][0] / dH, 1.0, hertz_tolerance);
    EXPECT_NEAR(t["max_normal_force"][0] / fH, 1.0, hertz_tolerance);
    std::printf("normal impact / Hertz: duration %.5f overlap %.5f force %.5f\n",
                t["contact_time"][0] / tH, t["max_overlap"][0] / dH, t["max_normal_force"][0] / fH);
  } else {
    // The damped linear oscillator, from k and c of eqs. (9) and (11).
    const Law l = s.law();
    const double tc = M_PI / std::sqrt(l.kn / m - std::pow(l.cn / (2 * m), 2));
    const double e = std::exp(-l.cn * tc / (2 * m));
    EXPECT_NEAR(t["contact_time"][0] / tc, 1.0, 0.01);
    EXPECT_NEAR(-t["vn_out"][0] / t["vn_in"][0] / e, 1.0, 0.01);
    std::printf("normal impact / damped oscillator: duration %.6f restitution %.6f (e = %.5f)\n",
                t["contact_time"][0] / tc, -t["vn_out"][0] / t["vn_in"][0] / e, e);
  }
}

// The restitution of every row: the set e (Hertz-Mindlin; the linear law's own e when h is
// given). On a sphere target the line of centres turns while the projectile slides past (by
// v_t t_c / 2R, 0.4 % of a radian at 80 deg), so the rebound along z of the first touch is the
// RK4 solution's, which follows the turning normal.
void check_restitution(const ImpactSetup &s) {
  auto t = table();
  ASSERT_FALSE(t["angle_deg"].empty());
  const double h = s.damping_ratio(), e = std::exp(-h * M_PI / std::sqrt(1 - h * h));
  const Impact reference(s.law(), s.body(), s.sphere_target);
  for (std::size_t k = 0; k < t["angle_deg"].size(); ++k) {
    const double vn = t["vn_in"][k];
    double expected = s.model == Model::linear ? e : s.e;
    if (s.sphere_target) expected = -reference.run(vn, t["vt_in"][k], t["omega_in"][k]).vn_out / vn;
    EXPECT_NEAR(-t["vn_out"][k] / vn, expected, 0.01 * expected)
        << "angle " << t["angle_deg"][k] << " spin " << t["omega_in"][k];
  }
}

// Oblique rows: gross sliding against Coulomb impulse theory, every row against RK4. Writes
// impact_reference.csv (psi_1, psi_2 and the rebound spin, measured and RK4) next to the case's
// output.
// coulomb_impulse false: the gross-sliding rows are not expected to follow Coulomb impulse
// theory (see ImpactLinearDashpotH) but to take more spin than it gives.
void check_oblique(const ImpactSetup &s, int min_sliding, int min_sticking,
                   bool coulomb_impulse = true) {
  auto t = table();
  const Body p = s.body();
  const Impact reference(s.law(), p, s.sphere_target);
  const double chi = (1 - s.nu) / (2 - s.nu), kappa = p.I / (p.m * p.R * p.R);
  int sliding = 0, sticking = 0;
  std::ofstream out(talus::test::case_output_dir() + "/impact_reference.csv");
  out.precision(10);
  out << "angle_deg,omega_in,vn_in,slip_in,psi1,psi2,psi2_reference,omega_out,"
         "omega_out_reference,vt_out,vt_out_reference\n";
  std::printf("angle  spin    psi1    psi2   vt_out/ref  omega_out/ref  regime\n");
  for (std::size_t k = 0; k < t["angle_deg"].size(); ++k) {
    const double angle = t["angle_deg"][k], vn = t["vn_in"][k], vt = t["vt_in"][k];
    const double w_in = t["omega_in"][k];
    const double slip = vt - p.R * w_in;  // the target starts at rest
    if (slip == 0) continue;
    const double speed = std::hypot(vn, slip);
    const double vt_out = t["vt_out"][k], w_out = t["omega_out"][k];
    // Contact-point slip at rebound: the target spins like the projectile, minus its start.
    const double w_target = s.sphere_target ? w_out - w_in : 0.0;
    const double psi1 = 2 * chi / s.mu * slip / -vn;
    const double psi2 = 2 * chi / s.mu * (vt_out - p.R * (w_out + w_target)) / -vn;
    const Result ref = reference.run(vn, vt, w_in);
    const double w_target_ref = s.sphere_target ? ref.omega_out - w_in : 0.0;
    const double psi2_ref =
        2 * chi / s.mu * (ref.vt_out - p.R * (ref.omega_out + w_target_ref)) / -vn;
    out << angle << "," << w_in << "," << vn << "," << slip << "," << psi1 << "," << psi2 << ","
        << psi2_ref << "," << w_out << "," << ref.omega_out << "," << vt_out << "," << ref.vt_out
        << "\n";
    EXPECT_NEAR(vt_out, ref.vt_out, 0.01 * speed) << "angle " << angle << " spin " << w_in;
    EXPECT_NEAR(w_out * p.R, ref.omega_out * p.R, 0.01 * speed) << "angle " << angle << " spin " << w_in;
    const double sign = slip > 0 ? 1.0 : -1.0;
    if (std::abs(slip) / -vn > 1.05 * (1 + 1 / kappa) * s.mu * (1 + s.e)) {
      const double dvn = t["vn_out"][k] - vn;
      const double vt_coulomb = vt - sign * s.mu * dvn;
      const double dw_coulomb = sign * s.mu * s.m_star() * dvn * p.R / p.I;
      if (coulomb_impulse) {
        EXPECT_NEAR(vt_out, vt_coulomb, 0.01 * std::abs(vt_coulomb)) << "angle " << angle;
        EXPECT_NEAR(w_out - w_in, dw_coulomb, 0.01 * std::abs(dw_coulomb)) << "angle " << angle;
      } else {
        EXPECT_GT(sign * (w_out - w_in), sign * dw_coulomb) << "angle " << angle;
      }
      std::printf("%5.1f %6.2f %7.3f %7.3f %10.5f %12.5f  sliding (Coulomb)\n", angle, w_in, psi1,
                  psi2, vt_out / vt_coulomb, (w_out - w_in) / dw_coulomb);
      ++sliding;
      continue;
    }
    std::printf("%5.1f %6.2f %7.3f %7.3f %10.5f %12.5f  stuck %.0f %% of the contact (RK4)\n",
                angle, w_in, psi1, psi2, vt_out / ref.vt_out, (w_out - w_in) / (ref.omega_out - w_in),
                100 * ref.stuck_fraction);
    if (ref.stuck_fraction > 0.25) ++sticking;
  }
  EXPECT_GE(sliding, min_sliding);
  EXPECT_GE(sticking, min_sticking);
}

}  // namespace

// Chung & Ooi Test 4 (cases/verification/impact/impact.opts), Hertz-Mindlin.
TEST(ImpactTest4HertzMindlin, NormalRestitutionMatchesSetValue) {
  check_restitution(alumina(Model::hertz_mindlin));
}
TEST(ImpactTest4HertzMindlin, NormalImpactMatchesHertzAndTheDampedSolution) {
  check_normal_impact(alumina(Model::hertz_mindlin), 0.015);
}
TEST(ImpactTest4HertzMindlin, ObliqueReboundFollowsSlidingAndStickingRegimes) {
  check_oblique(alumina(Model::hertz_mindlin), 5, 2);
}

// The same with the linear spring-dashpot, damping from e = 0.98.
TEST(ImpactTest4Linear, NormalImpactIsTheDampedOscillator) {
  check_normal_impact(alumina(Model::linear), 0.0);
}
TEST(ImpactTest4Linear, NormalRestitutionMatchesSetValue) { check_restitution(alumina(Model::linear)); }
TEST(ImpactTest4Linear, ObliqueReboundFollowsSlidingAndStickingRegimes) {
  check_oblique(alumina(Model::linear), 5, 2);
}

// The linear law with the papers' dashpot h = 0.11 (restitution exp(-h pi / sqrt(1 - h^2))
// = 0.705), the Al-oxide sphere at a few angles. Its gross-sliding rows do not follow Coulomb
// impulse theory, by the Cundall-Strack slider (include/talus/dem/contact_model.hpp): the
// contact sticks while the SPRING force is below mu F_n and then transmits spring + dashpot.
// At first touch F_n = c_n |v_n| and the spring is still slack while the dashpot gives
// c_t |v_t|, above mu F_n whenever tan(theta) > mu c_n / c_t = mu / sqrt(k_s / k_n) (8.4 deg
// here): the sphere takes more tangential impulse than mu times the normal one (measured
// spin +6.9 % at 30 deg, +5.7 % at 60 deg). The independent RK4 of the same rule agrees
// within 1 % on every row; with e = 0.98 (ImpactTest4Linear) the dashpot is 17 times weaker
// and the excess stays within the 1 % of Coulomb theory.
TEST(ImpactLinearDashpotH, NormalImpactIsTheDampedOscillator) {
  ImpactSetup s = alumina(Model::linear);
  s.h = 0.11;
  check_normal_impact(s, 0.0);
  check_restitution(s);
}
TEST(ImpactLinearDashpotH, ObliqueReboundMatchesTheContactEquations) {
  ImpactSetup s = alumina(Model::linear);
  s.h = 0.11;
  s.e = std::exp(-0.11 * M_PI / std::sqrt(1 - 0.11 * 0.11));
  check_oblique(s, 1, 1, false);
}

// Chung & Ooi Test 5 (cases/verification/impact/test5.opts, constant normal speed; wall_spin.opts:
// head-on with varying initial spin) and the sphere-sphere tests (spheres.opts: varying tangential speed; spheres_spin.opts: varying
// initial spin, no normal-incidence row), elastic: every check above, case by case.
void check_elastic_case(const ImpactSetup &s, bool normal_row, int min_sliding) {
  if (normal_row) check_normal_impact(s, 0.01);
  check_restitution(s);
  check_oblique(s, min_sliding, 2);
}
TEST(ImpactTest5HertzMindlin, ReboundMatchesTheReferences) {
  check_elastic_case(aluminium(Model::hertz_mindlin, false), true, 5);
}
TEST(ImpactTest5Linear, ReboundMatchesTheReferences) {
  check_elastic_case(aluminium(Model::linear, false), true, 5);
}
TEST(ImpactWallSpinHertzMindlin, ReboundMatchesTheReferences) {
  check_elastic_case(aluminium(Model::hertz_mindlin, false), false, 3);
}
TEST(ImpactWallSpinLinear, ReboundMatchesTheReferences) {
  check_elastic_case(aluminium(Model::linear, false), false, 3);
}
TEST(ImpactSpheresHertzMindlin, ReboundMatchesTheReferences) {
  check_elastic_case(aluminium(Model::hertz_mindlin, true), true, 5);
}
TEST(ImpactSpheresLinear, ReboundMatchesTheReferences) {
  check_elastic_case(aluminium(Model::linear, true), true, 5);
}
TEST(ImpactSpheresSpinHertzMindlin, ReboundMatchesTheReferences) {
  check_elastic_case(aluminium(Model::hertz_mindlin, true), false, 3);
}
TEST(ImpactSpheresSpinLinear, ReboundMatchesTheReferences) {
  check_elastic_case(aluminium(Model::linear, true), false, 3);
}

// impact.csv of the shipped case (no spin) has exactly the columns issue 3 specifies.
TEST(ImpactTest4HertzMindlin, CsvHeaderIsTheSpecifiedOne) {
  std::ifstream in(talus::test::case_output_dir() + "/impact.csv");
  std::string header;
  ASSERT_TRUE(std::getline(in, header));
  EXPECT_EQ(header,
            "angle_deg,vn_in,vt_in,vn_out,vt_out,omega_out,contact_time,max_overlap,max_normal_force");
}

// The snapshots of the Test 4 case hold every particle field (written through
// io::PointWriter), one point per sphere and per body, read back with the HDF5 library.
TEST(ImpactTest4HertzMindlin, SnapshotsHoldEveryParticleField) {
  const std::string dir = talus::test::case_output_dir();
  std::vector<hsize_t> dims;
  const auto radius = talus::test::read_hdf5_dataset(dir + "/spheres_1.h5", "/radius", &dims);
  ASSERT_EQ(radius.size(), table()["angle_deg"].size());
  for (double r : radius) EXPECT_DOUBLE_EQ(r, alumina(Model::hertz_mindlin).R);
  for (const char *name : {"/xyz", "/velocity", "/angular_velocity", "/body_id", "/size_class", "/material"})
    EXPECT_TRUE(talus::test::hdf5_has_dataset(dir + "/spheres_1.h5", name)) << name;
  const auto q = talus::test::read_hdf5_dataset(dir + "/bodies_1.h5", "/orientation", &dims);
  ASSERT_EQ(dims.size(), 2u);
  ASSERT_EQ(dims[1], 4u);
  for (std::size_t p = 0; p < dims[0]; ++p)
    EXPECT_NEAR(q[4 * p] * q[4 * p] + q[4 * p + 1] * q[4 * p + 1] + q[4 * p + 2] * q[4 * p + 2] +
                    q[4 * p + 3] * q[4 * p + 3], 1.0, 1e-12);
  for (const char *name : {"/velocity", "/angular_velocity", "/diameter", "/mass", "/body_id",
                           "/size_class", "/material", "/frozen"})
    EXPECT_TRUE(talus::test::hdf5_has_dataset(dir + "/bodies_1.h5", name)) << name;
}
