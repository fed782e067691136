// Stress-form viscous term on the MAC grid (see include/talus/flow/viscous.hpp).
#include "talus/flow/viscous.hpp"

namespace talus::flow {

void add_viscous_term(const MomentumStencil &s, const View &mu, const View &rho,
                      StressPart part) {
  // The transpose part keeps one of the two normal-stress halves and drops du_c/dx_d.
  const PetscReal normal_factor = part == StressPart::full ? 2.0 : 1.0;
  const PetscReal gradient = part == StressPart::full ? 1.0 : 0.0;
  for (int c = 0; c < 3; ++c) {
    if (!s.active[c]) continue;
    const View &uc = s.u[c];
    // Normal stress tau_cc at cell q: 2 mu du_c/dx_c.
    auto normal = [&](const Index &q) {
      return normal_factor * mu(q) * (uc(shifted(q, c, 1)) - uc(q)) / s.h[c];
    };
    // Shear stress tau_cd on the edge above face p in direction d.
    auto shear = [&](const Index &p, int d) {
      const Index pd = shifted(p, d, 1);
      return edge_viscosity(mu, p, c, d) * (gradient * (uc(pd) - uc(p)) / s.h[d] +
                                            (s.u[d](pd) - s.u[d](shifted(pd, c, -1))) / s.h[c]);
    };
    for_each(s.faces[c], [&](const Index &p) {
      PetscReal div = (normal(p) - normal(shifted(p, c, -1))) / s.h[c];
      for (int d = 0; d < 3; ++d) {
        if (d == c || !s.active[d]) continue;
        div += (shear(p, d) - shear(shifted(p, d, -1), d)) / s.h[d];
      }
      s.out[c](p) += div * 2.0 / (rho(p) + rho(shifted(p, c, -1)));
    });
  }
}

}  // namespace talus::flow
