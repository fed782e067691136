// The viscous term of the momentum equation in stress form for variable viscosity,
//   (1/rho_f) div( mu (grad u + grad u^T) ),
// on the MAC grid: normal stresses at cell centres with the cell's mu, shear stresses on the
// cell edges with mu averaged over the four cells around the edge (edge_viscosity), rho_f the
// mean of the two cells beside the face. For constant mu and a divergence-free field it equals
// nu lap(u). With -flow_viscous explicit the whole term is explicit (Fluid::stable_step's
// "viscous" limit); with -flow_viscous implicit the part div(mu grad u_c) of each component is
// Crank-Nicolson (viscous_solver.hpp) and only the transpose part div(mu grad u^T), which
// vanishes for constant mu and div u = 0, stays explicit here. Covered by the Poiseuille and
// Couette cases (exact for their profiles) and the Taylor-Green convergence test, both modes.
#pragma once
#include "talus/flow/advection.hpp"

namespace talus::flow {

enum class StressPart {
  full,      // mu (grad u + grad u^T)
  transpose  // mu grad u^T: what stays explicit when the rest is implicit
};

// mu on the c-d edge above face a of component c in direction d: the mean of the four cells
// around it.
inline PetscReal edge_viscosity(const View &mu, const Index &a, int c, int d) {
  const Index ad = shifted(a, d, 1);
  return 0.25 * (mu(a) + mu(shifted(a, c, -1)) + mu(ad) + mu(shifted(ad, c, -1)));
}

// Adds the viscous term (or its transpose part) to s.out[c] on s.faces[c]; mu and rho are
// ghosted cell arrays.
void add_viscous_term(const MomentumStencil &s, const View &mu, const View &rho,
                      StressPart part = StressPart::full);

}  // namespace talus::flow
