// Independent references for the impact checks (tests/verification/impact_check.cpp): the
// contact equations of one sphere against a rigid flat wall or against a free identical sphere,
// written out here from the published laws and integrated by classical RK4 in the plane of
// the impact (x along the tangential incidence, z along the normal at first touch, spin about
// y), with none of the code under test:
//  - Hertz-Mindlin with the damping of the centrifuge paper (003, eqs. 6-14):
//      F_n = 4/3 E* sqrt(R*) d^(3/2) + 2 sqrt(5/6) beta sqrt(S_n m*) v_n,  S_n = 2 E* sqrt(R* d)
//      F_t = -S_t xi + 2 sqrt(5/6) beta sqrt(S_t m*) v_t,  S_t = 8 G* sqrt(R* d),
//      beta = ln e / sqrt(ln^2 e + pi^2);
//  - the linear spring-dashpot of the gravel papers (000/001, eqs. 9-11, Tsuji et al. 1992):
//      F_n = k_n d - c_n v_n, F_t = -k_s xi - c_s v_t, k_s = k_n / (2 (1 + nu)),
//      c_n = 2 h sqrt(m* k_n), c_s = c_n sqrt(k_s / k_n), k_n of eq. 9 or given;
// both with the Coulomb slider of Cundall & Strack (1979) in series with the parallel spring
// and dashpot, as LIGGGHTS (the DEM code of paper 004) states it: the spring force |k_t xi| is
// compared with mu max(F_n, 0); below it F_t = spring + dashpot, above it the contact slides,
// F_t = the spring force scaled to the limit (no dashpot) and xi is reset to the displacement
// whose spring force is the limit. The tangential displacement xi = int v_t dt is kept in the
// contact plane as the line of centres turns. The contact point is on the wall (lever arm R - d) or half-way through the overlap
// (R - d/2). Step: the contact time / 20000 (RK4 errors ~1e-10; the Coulomb reset after each
// step is first order, ~1e-5 relative).
// Closed forms used by the checks as well:
//  - Hertz's elastic impact (Johnson 1985, 11.4): duration 2.8683 (m*^2/(R* E*^2 v))^(1/5),
//    maximum overlap (15 m* v^2 / (16 E* sqrt(R*)))^(2/5), maximum force 4/3 E* sqrt(R*) d^(3/2);
//  - the damped linear oscillator: contact time pi / sqrt(k/m* - (c/2m*)^2) and restitution
//    exp(-c t_c / 2m*);
//  - Coulomb impulse theory for gross sliding (Maw, Barber & Fawcett 1976, the sliding branch):
//    dv_t = -s mu dv_n, d omega = s mu m* dv_n R / I (s the sign of the incident slip).
#pragma once

#include <algorithm>
#include <cmath>

namespace impact_reference {

// One contact law with its material parameters, as the check states them.
struct Law {
  bool hertz = true;
  double E_star = 0, G_star = 0;  // Hertz-Mindlin (Pa)
  double kn = 0, ks = 0, cn = 0, cs = 0;  // linear spring-dashpot (N/m, N s/m)
  double beta = 0;  // Hertz-Mindlin damping, <= 0
  double mu = 0;
};

struct Body {
  double R = 0, m = 0, I = 0;
};

struct Result {
  double vn_out = 0, vt_out = 0, omega_out = 0;  // relative to the target; spin of the projectile
  double contact_time = 0, max_overlap = 0, max_force = 0;
  double stuck_fraction = 0;  // fraction of the contact time below the Coulomb limit
};

inline double beta_of(double e) {
  const double l = std::log(e);
  return l / std::sqrt(l * l + M_PI * M_PI);
}

inline double hertz_time(double m_star, double R_star, double E_star, double v) {
  return 2.8683 * std::pow(m_star * m_star / (R_star * E_star * E_star * v), 0.2);
}

// Planar impact of `p` (centre at height R above the touching point, velocity (vt, vn), spin w
// about y) on a rigid wall z = 0 (sphere_target false) or on a resting free copy of itself
// below (sphere_target true).
class Impact {
 public:
  Impact(const Law &law, const Body &p, bool sphere_target)
      : law_(law), p_(p), sphere_(sphere_target),
        m_star_(sphere_target ? p.m / 2 : p.m), R_star_(sphere_target ? p.R / 2 : p.R) {}

  Result run(double vn0, double vt0, double w0) const {
    // state: xA zA uA vA wA | xB zB uB vB wB | xi
    double s[11] = {0, p_.R, vt0, vn0, w0, 0, -p_.R, 0, 0, 0, 0};
    const double v = std::abs(vn0);
    const double tc = law_.hertz ? hertz_time(m_star_, R_star_, law_.E_star, v)
                                 : M_PI * std::sqrt(m_star_ / law_.kn);
    const double h = tc / 20000;
    Result r{};
    double t = 0, last = 0;
    for (int step = 0; step < 10000000; ++step) {
      double k[4][11], tmp[11];
      Forces f = forces(s);
      r.max_force = std::max(r.max_force, f.fn);
      if (f.stuck) r.stuck_fraction += h;
      rhs(s, k[0]);
      for (int i = 0; i < 11; ++i) tmp[i] = s[i] + 0.5 * h * k[0][i];
      rhs(tmp, k[1]);
      for (int i = 0; i < 11; ++i) tmp[i] = s[i] + 0.5 * h * k[1][i];
      rhs(tmp, k[2]);
      for (int i = 0; i < 11; ++i) tmp[i] = s[i] + h * k[2][i];
      rhs(tmp, k[3]);
      for (int i = 0; i < 11; ++i) s[i] += h / 6 * (k[0][i] + 2 * k[1][i] + 2 * k[2][i] + k[3][i]);
      t += h;
      // Coulomb: while sliding, the spring holds the limit (the force is the spring's alone).
      f = forces(s);
      if (f.sliding) s[10] = -f.ft / f.kt;
      const double d = overlap(s);
      r.max_overlap = std::max(r.max_overlap, d);
      if (d <= 0 && step > 10) {
        r.contact_time = t - h + h * last / (last - d);
        break;
      }
      last = d;
    }
    r.stuck_fraction /= t;
    r.vn_out = s[3] - s[8];
    r.vt_out = s[2] - s[7];
    r.omega_out = s[4];
    return r;
  }

 private:
  struct Forces {
    double nx, nz, fn, ft, kt;  // normal (from the target to the projectile), forces, k_t
    double vt;                  // slip of the contact point along the tangent
    double lever_a, lever_b;    // distances from the centres to the contact point
    bool stuck, sliding;
  };

  double overlap(const double *s) const {
    return sphere_ ? 2 * p_.R - std::hypot(s[0] - s[5], s[1] - s[6]) : p_.R - s[1];
  }

  Forces forces(const double *s) const {
    Forces f{};
    const double d = overlap(s);
    if (sphere_) {
      const double dist = std::hypot(s[0] - s[5], s[1] - s[6]);
      f.nx = (s[0] - s[5]) / dist;
      f.nz = (s[1] - s[6]) / dist;
      f.lever_a = f.lever_b = p_.R - d / 2;
    } else {
      f.nx = 0, f.nz = 1;
      f.lever_a = p_.R - d;
    }
    if (d <= 0) return f;
    // tangent t = (n_z, -n_x) (x at first touch); contact-point velocities, omega x r with
    // r = -lever n for the projectile and +lever n for the target.
    const double tx = f.nz, tz = -f.nx;
    double vcx = s[2] + s[4] * (-f.lever_a * f.nz), vcz = s[3] - s[4] * (-f.lever_a * f.nx);
    if (sphere_) {
      vcx -= s[7] + s[9] * (f.lever_b * f.nz);
      vcz -= s[8] - s[9] * (f.lever_b * f.nx);
    }
    const double vn = vcx * f.nx + vcz * f.nz, vt = vcx * tx + vcz * tz;
    f.vt = vt;
    double spring, dashpot;
    if (law_.hertz) {
      const double root = std::sqrt(R_star_ * d);
      const double sn = 2 * law_.E_star * root, st = 8 * law_.G_star * root;
      const double damping = 2 * std::sqrt(5.0 / 6.0) * law_.beta;
      f.fn = 2.0 / 3.0 * sn * d + damping * std::sqrt(sn * m_star_) * vn;
      f.kt = st;
      spring = -st * s[10];
      dashpot = damping * std::sqrt(st * m_star_) * vt;
    } else {
      f.fn = law_.kn * d - law_.cn * vn;
      f.kt = law_.ks;
      spring = -law_.ks * s[10];
      dashpot = -law_.cs * vt;
    }
    const double limit = law_.mu * std::max(f.fn, 0.0);
    // Sliding: the spring force beyond the limit, or at the limit (where the reset after each
    // step leaves it) while the slip still loads it (v_t along xi); an RK4 stage taken there
    // as sticking would add the dashpot's force to a sliding contact.
    f.sliding = std::abs(spring) > limit ||
                (std::abs(spring) >= limit * (1 - 1e-9) && vt * s[10] > 0);
    f.stuck = std::abs(spring) < limit * (1 - 1e-9);
    f.ft = f.sliding ? std::copysign(limit, spring) : spring + dashpot;
    return f;
  }

  // d/dt of the state.
  void rhs(const double *s, double *ds) const {
    const Forces f = forces(s);
    const double tx = f.nz, tz = -f.nx;
    const double Fx = f.fn * f.nx + f.ft * tx, Fz = f.fn * f.nz + f.ft * tz;
    // torque about y of r x F, r = -lever n (projectile): (r x F)_y = r_z F_x - r_x F_z
    const double ta = -f.lever_a * f.nz * Fx + f.lever_a * f.nx * Fz;
    ds[0] = s[2], ds[1] = s[3], ds[2] = Fx / p_.m, ds[3] = Fz / p_.m, ds[4] = ta / p_.I;
    for (int i = 5; i < 10; ++i) ds[i] = 0;
    if (sphere_) {
      // the target: -F at r = +lever n, the same torque as the projectile's
      const double tb = f.lever_b * f.nz * -Fx - f.lever_b * f.nx * -Fz;
      ds[5] = s[7], ds[6] = s[8], ds[7] = -Fx / p_.m, ds[8] = -Fz / p_.m, ds[9] = tb / p_.I;
    }
    ds[10] = f.vt;  // the tangential displacement follows the slip (0 out of contact)
  }

  Law law_;
  Body p_;
  bool sphere_;
  double m_star_, R_star_;
};

}  // namespace impact_reference
