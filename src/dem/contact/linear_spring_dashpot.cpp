// Linear spring-dashpot contact law of the gravel papers (000/001, eqs. 9-11, after Tsuji et
// al. 1992):
//   k_n = { 4/9 R* (E/(1 - nu^2))^2 e_n }^(1/3)          (9)  e_n: a reference spring force
//   k_s / k_n = s_0 = 1 / (2 (1 + nu))                    (10)
//   c_n = 2 h sqrt(m* k_n),  c_s = c_n sqrt(s_0)          (11)
//   F = k_n d_n + c_n v_n (repulsive),  F_t = -k_s d_t - c_s v_t,  |F_t| <= mu F_n.
// Eq. (9) is the secant stiffness of a Hertz contact between two spheres of one material at
// force e_n; for a pair of materials E/(1-nu^2) is written 2 E* (identical for one material,
// and right for a rigid wall), and nu of eq. (10) is the pair's mean Poisson ratio.
// Options:
//   -dem_linear_spring_dashpot_stiffness tsuji|given   eq. (9), or -dem_linear_spring_dashpot_kn
//   -dem_linear_spring_dashpot_reference_force e_n (N) of eq. (9)
//   -dem_linear_spring_dashpot_kn k_n (N/m) when stiffness = given
//   -dem_linear_spring_dashpot_damping restitution|dashpot_h
//        restitution: h = -ln e / sqrt(pi^2 + ln^2 e), which gives exactly the pair's e for a
//        head-on impact; dashpot_h: the papers' h (-dem_linear_spring_dashpot_h, 0.11 there)
// Tests: tests/unit/dem_contact_test.cpp (restitution and contact time against the damped
// oscillator solution).
#include <cmath>
#include <tuple>

#include "talus/core/options.hpp"
#include "talus/dem/contact_pass.hpp"

// The law runs on packets (lanes.hpp), always inlined; GCC reports their ABI at the end of the
// file, past any pop.
#pragma GCC diagnostic ignored "-Wpsabi"

namespace talus::dem {

namespace {

class LinearSpringDashpot final : public ContactLaw<LinearSpringDashpot> {
 public:
  PetscErrorCode set_from_options(MPI_Comm comm) override {
    std::string stiffness = given_stiffness_ ? "given" : "tsuji";
    std::string damping = from_restitution_ ? "restitution" : "dashpot_h";
    PetscFunctionBeginUser;
    PetscOptionsBegin(comm, "", "Linear spring-dashpot contact", "");
    PetscCall(opt::choice(PetscOptionsObject, "-dem_linear_spring_dashpot_stiffness",
                          "Normal stiffness: tsuji (Hertz-based, eq. 9) or given (-..._kn)",
                          {"tsuji", "given"}, stiffness, &stiffness));
    PetscCall(opt::real(PetscOptionsObject, "-dem_linear_spring_dashpot_reference_force",
                        "Reference spring force e_n of eq. (9) (N)", reference_force_,
                        &reference_force_, opt::Positive));
    PetscCall(opt::real(PetscOptionsObject, "-dem_linear_spring_dashpot_kn",
                        "Normal stiffness k_n when stiffness = given (N/m)", kn_, &kn_,
                        opt::Positive));
    PetscCall(opt::choice(PetscOptionsObject, "-dem_linear_spring_dashpot_damping",
                          "Dashpot from the pair's restitution or from the papers' h",
                          {"restitution", "dashpot_h"}, damping, &damping));
    PetscCall(opt::real(PetscOptionsObject, "-dem_linear_spring_dashpot_h",
                        "Dashpot coefficient h of eq. (11) when damping = dashpot_h", h_, &h_,
                        opt::Range{0, 1, false, true}));
    PetscOptionsEnd();
    given_stiffness_ = stiffness == "given";
    from_restitution_ = damping == "restitution";
    PetscFunctionReturn(PETSC_SUCCESS);
  }

  // Per material pair: 2 E* (eq. 9), the damping ratio h, k_s/k_n = 1/(2(1+nu)) and its
  // square root, and mu.
  template <class T>
  struct Pair {
    T twice_modulus, h, shear_ratio, shear_ratio_root, friction;
    auto fields() { return std::tie(twice_modulus, h, shear_ratio, shear_ratio_root, friction); }
  };
  Pair<PetscReal> prepare(const PairProperties &p) const {
    const PetscReal s0 = 1.0 / (2.0 * (1.0 + p.mean_poisson_ratio));
    return {2.0 * p.effective_modulus, damping_ratio(p), s0, std::sqrt(s0), p.friction};
  }
  template <class T>
  [[gnu::always_inline]] ContactOutput<T> evaluate(const Pair<T> &p, const ContactInput<T> &c,
                                                   lanes::Vector3<T> *tangential, PetscReal dt) const {
    const lanes::Vector3<T> &n = c.normal;
    const T m = c.effective_mass;
    const T kn = normal_stiffness(p.twice_modulus, c.effective_radius);
    const T cn = 2.0 * p.h * lanes::sqrt(m * kn);
    const T vn = c.velocity.dot(n);
    const lanes::Vector3<T> vt = c.velocity - vn * n;
    const T fn = kn * c.overlap - cn * vn;
    const T fn_repulsive = lanes::select(fn > 0.0, fn, lanes::broadcast<T>(0.0));
    const lanes::Vector3<T> ft = tangential_spring_force(tangential, n, vt, p.shear_ratio * kn,
                                                         cn * p.shear_ratio_root, p.friction, fn_repulsive, dt);
    return {fn * n + ft, fn_repulsive, kn};
  }

  // Half the damped period pi / (omega_0 sqrt(1 - h^2)): independent of the speed.
  PetscReal contact_time(const PairProperties &p, PetscReal R, PetscReal m,
                         PetscReal speed) const override {
    const PetscReal h = damping_ratio(p);
    return M_PI / (std::sqrt(normal_stiffness(2.0 * p.effective_modulus, R) / m) * std::sqrt(1.0 - h * h));
  }
  // Eqs. (9-11) as they are (independent of the overlap).
  LinearisedContact linearised(const PairProperties &p, PetscReal R, PetscReal m,
                               PetscReal speed) const override {
    const Pair<PetscReal> q = prepare(p);
    const PetscReal kn = normal_stiffness(q.twice_modulus, R), cn = 2.0 * q.h * std::sqrt(m * kn);
    return {kn, cn, q.shear_ratio * kn, cn * q.shear_ratio_root};
  }
  // The linearised spring of eq. (9) is far softer than the material at its contact area.
  bool rayleigh_limited() const override { return false; }

 private:
  // Eq. (9) from the pair's 2 E*.
  template <class T>
  [[gnu::always_inline]] T normal_stiffness(T twice_modulus, T R) const {
    if (given_stiffness_) return lanes::broadcast<T>(kn_);
    return lanes::cbrt(4.0 / 9.0 * R * twice_modulus * twice_modulus * reference_force_);
  }
  PetscReal damping_ratio(const PairProperties &p) const {
    if (!from_restitution_) return h_;
    const PetscReal l = std::log(p.restitution);
    return -l / std::sqrt(M_PI * M_PI + l * l);
  }

  bool given_stiffness_ = false;
  bool from_restitution_ = true;
  PetscReal reference_force_ = 10.0;
  PetscReal kn_ = 1.0e6;
  PetscReal h_ = 0.11;
};

}  // namespace

std::unique_ptr<ContactModel> make_linear_spring_dashpot() {
  return std::make_unique<LinearSpringDashpot>();
}

}  // namespace talus::dem
