// Hertz-Mindlin contact law with the damping of the centrifuge paper (003, eqs. 6-14; as in
// EDEM and Tsuji et al. 1992):
//   F_n   = 4/3 E* sqrt(R*) d_n^(3/2)                          (6)
//   F_n^d = 2 sqrt(5/6) beta sqrt(S_n m*) v_n   (opposing v_n)  (9)
//   beta  = ln e / sqrt(ln^2 e + pi^2)                          (10)
//   S_n   = 2 E* sqrt(R* d_n)                                   (11)
//   F_t   = -S_t d_t,  S_t = 8 G* sqrt(R* d_n)                  (12, 13)
//   F_t^d = 2 sqrt(5/6) beta sqrt(S_t m*) v_t   (opposing v_t)  (14)
// with the tangential displacement d_t kept as history and |F_t| <= mu_s F_n (Coulomb).
// E*, G*, e and mu_s come from the material pair; R* and m* from the contact.
// The total normal force may turn slightly attractive at the end of a damped impact (the
// dashpot pulls while the overlap closes); it is not cut off, so the restitution stays a
// property of the law alone. The Coulomb limit uses max(F_n, 0).
// Options: none. Tests: tests/unit/dem_contact_test.cpp (Hertz duration, overlap, force,
// restitution) and the impact case (Chung & Ooi 2011, Test 4).
#include <cmath>
#include <tuple>

#include "talus/dem/contact_pass.hpp"

// The law runs on packets (lanes.hpp), always inlined; GCC reports their ABI at the end of the
// file, past any pop.
#pragma GCC diagnostic ignored "-Wpsabi"

namespace talus::dem {

namespace {

// beta of eq. (10); e = 1 gives 0 (no damping).
PetscReal beta_of(PetscReal restitution) {
  const PetscReal l = std::log(restitution);
  return l / std::sqrt(l * l + M_PI * M_PI);
}

class HertzMindlin final : public ContactLaw<HertzMindlin> {
 public:
  // Per material pair: 2 E* and 8 G* of eqs. (11, 13), the damping factor 2 sqrt(5/6) beta of
  // eqs. (9, 14) and sqrt(4 G*/E*), with which sqrt(S_t m*) = sqrt(S_n m*) sqrt(4 G*/E*) saves
  // a square root per contact.
  template <class T>
  struct Pair {
    T twice_modulus, eight_shear_modulus, damping, shear_root, friction;
    auto fields() { return std::tie(twice_modulus, eight_shear_modulus, damping, shear_root, friction); }
  };
  Pair<PetscReal> prepare(const PairProperties &p) const {
    return {2.0 * p.effective_modulus, 8.0 * p.effective_shear_modulus,
            2.0 * std::sqrt(5.0 / 6.0) * beta_of(p.restitution),  // <= 0
            std::sqrt(4.0 * p.effective_shear_modulus / p.effective_modulus), p.friction};
  }
  template <class T>
  [[gnu::always_inline]] ContactOutput<T> evaluate(const Pair<T> &p, const ContactInput<T> &c,
                                                   lanes::Vector3<T> *tangential, PetscReal dt) const {
    const lanes::Vector3<T> &n = c.normal;
    const T d = c.overlap;
    const T vn = c.velocity.dot(n);
    const lanes::Vector3<T> vt = c.velocity - vn * n;
    const T root = lanes::sqrt(c.effective_radius * d);
    const T sn = p.twice_modulus * root;
    const T st = p.eight_shear_modulus * root;
    const T normal_root = lanes::sqrt(sn * c.effective_mass);
    const T fn = 2.0 / 3.0 * sn * d + p.damping * normal_root * vn;
    const T ct = -p.damping * normal_root * p.shear_root;
    const T fn_repulsive = lanes::select(fn > 0.0, fn, lanes::broadcast<T>(0.0));
    const lanes::Vector3<T> ft = tangential_spring_force(tangential, n, vt, st, ct, p.friction, fn_repulsive, dt);
    return {fn * n + ft, fn_repulsive, sn};
  }

  // Hertz's duration of an elastic impact, t_H = 2.868 (m*^2 / (R* E*^2 v))^(1/5)
  // (eq. 22 of the centrifuge paper; Johnson 1985, section 11.4).
  PetscReal contact_time(const PairProperties &p, PetscReal R, PetscReal m,
                         PetscReal speed) const override {
    return 2.868 * std::pow(m * m / (R * p.effective_modulus * p.effective_modulus * speed), 0.2);
  }
  // Eqs. (9, 11-14) at the elastic maximum overlap of a head-on impact at `speed`,
  // d = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5) (Johnson 1985, section 11.4). Springs and
  // dashpots both grow as d^(1/4), so the deepest overlap gives the shortest stable step; the
  // contacts of a bed at rest are far shallower (the Couette bed's floor: 1.6 % of a 1 m/s
  // impact's overlap, their w and c/M 2.8 times lower), which covers their number (see
  // DemSystem::step_limit).
  LinearisedContact linearised(const PairProperties &pp, PetscReal R, PetscReal m,
                               PetscReal speed) const override {
    const Pair<PetscReal> p = prepare(pp);
    const PetscReal d =
        std::pow(15.0 * m * speed * speed / (16.0 * pp.effective_modulus * std::sqrt(R)), 0.4);
    const PetscReal root = std::sqrt(R * d);
    const PetscReal sn = p.twice_modulus * root, cn = -p.damping * std::sqrt(sn * m);
    return {sn, cn, p.eight_shear_modulus * root, cn * p.shear_root};
  }
  bool rayleigh_limited() const override { return true; }
};

}  // namespace

std::unique_ptr<ContactModel> make_hertz_mindlin() { return std::make_unique<HertzMindlin>(); }

}  // namespace talus::dem
