// Materials by name (Young's modulus E, Poisson's ratio nu, density rho) and the properties of
// every pair of materials (restitution, sliding and rolling friction, cohesion energy density),
// walls included: a wall is given a material like any body.
//
// Options (read by MaterialTable::from_options):
//   -dem_materials a,b,...              names, in order; index = position (default "particle,wall")
//   -dem_material_<name>_E / _nu / _rho   E (Pa), nu in [0, 0.5), rho (kg/m^3)
//   -dem_material_<name>_rigid          an undeformable material (a rigid wall: it adds nothing
//                                       to 1/E*, Chung & Ooi's "rigid wall")
//   -dem_restitution, -dem_friction, -dem_rolling_friction, -dem_cohesion_energy_density
//                                       defaults for every pair
//   -dem_pair_<a>_<b>_restitution / _friction / _rolling_friction / _cohesion_energy_density
//                                       one pair (either order of names)
// Effective pair quantities (centrifuge paper 003, eqs. 7-8 and Mindlin's shear modulus):
//   1/E* = (1 - nu_i^2)/E_i + (1 - nu_j^2)/E_j,   1/G* = (2 - nu_i)/G_i + (2 - nu_j)/G_j,
//   G = E / (2 (1 + nu)).
// Covered by tests/unit/dem_contact_test.cpp.
#pragma once
#include <petscsys.h>

#include <cstdint>
#include <string>
#include <vector>

#include "talus/core/petsc_compat.hpp"

namespace talus::dem {

struct Material {
  std::string name;
  PetscReal youngs_modulus = 7.0e10;  // Pa
  PetscReal poisson_ratio = 0.25;
  PetscReal density = 2650.0;  // kg/m^3
  bool rigid = false;
  PetscReal shear_modulus() const { return youngs_modulus / (2.0 * (1.0 + poisson_ratio)); }
};

struct PairProperties {
  PetscReal restitution = 0.5;
  PetscReal friction = 0.5;          // Coulomb (static) sliding friction coefficient mu_s
  PetscReal rolling_friction = 0.0;  // mu_r (eq. 15), dimensionless
  PetscReal cohesion_energy_density = 0.0;  // k_cohesion (J/m^3 = N/m^2, eq. 16)
  // Derived for the pair:
  PetscReal effective_modulus = 0.0;        // E*
  PetscReal effective_shear_modulus = 0.0;  // G*
  PetscReal mean_poisson_ratio = 0.0;       // for k_s/k_n = 1/(2(1+nu)) of mixed pairs
};

class MaterialTable {
 public:
  PetscErrorCode from_options(MPI_Comm comm);
  // For tests and scenes that build materials in code: adds a material and sets every pair
  // touching it to `defaults`.
  int add(const Material &m, const PairProperties &defaults);
  void set_pair(int a, int b, const PairProperties &p);

  int size() const { return static_cast<int>(materials_.size()); }
  const Material &material(int i) const { return materials_[i]; }
  // -1 when absent.
  int index(const std::string &name) const;
  const PairProperties &pair(int a, int b) const { return pairs_[a * size() + b]; }
  std::vector<std::string> names() const;
  // Changes whenever a material or a pair is set, for what is derived from the table and kept
  // (DemSystem's step limit).
  std::uint64_t version() const { return version_; }

 private:
  void derive(PairProperties *p, int a, int b) const;
  std::vector<Material> materials_;
  std::vector<PairProperties> pairs_;  // size() x size(), symmetric
  std::uint64_t version_ = 0;
};

}  // namespace talus::dem
