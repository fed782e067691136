// Materials and pair properties from options (see include/talus/dem/materials.hpp).
#include "talus/dem/materials.hpp"

#include <sstream>

#include "talus/core/options.hpp"

namespace talus::dem {

namespace {
std::vector<std::string> split_names(const std::string &list) {
  std::vector<std::string> out;
  std::stringstream in(list);
  for (std::string name; std::getline(in, name, ',');)
    if (!name.empty()) out.push_back(name);
  return out;
}
}  // namespace

void MaterialTable::derive(PairProperties *p, int a, int b) const {
  const Material &ma = materials_[a], &mb = materials_[b];
  auto compliance = [](const Material &m) {
    return m.rigid ? 0.0 : (1.0 - m.poisson_ratio * m.poisson_ratio) / m.youngs_modulus;
  };
  auto shear_compliance = [](const Material &m) {
    return m.rigid ? 0.0 : (2.0 - m.poisson_ratio) / m.shear_modulus();
  };
  const PetscReal c = compliance(ma) + compliance(mb);
  const PetscReal cs = shear_compliance(ma) + shear_compliance(mb);
  p->effective_modulus = c > 0 ? 1.0 / c : PETSC_MAX_REAL;
  p->effective_shear_modulus = cs > 0 ? 1.0 / cs : PETSC_MAX_REAL;
  // A rigid partner does not deform: the pair's Poisson ratio is the deformable one's.
  if (ma.rigid != mb.rigid)
    p->mean_poisson_ratio = ma.rigid ? mb.poisson_ratio : ma.poisson_ratio;
  else
    p->mean_poisson_ratio = 0.5 * (ma.poisson_ratio + mb.poisson_ratio);
}

int MaterialTable::add(const Material &m, const PairProperties &defaults) {
  const int n = size();
  std::vector<PairProperties> grown((n + 1) * (n + 1), defaults);
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) grown[a * (n + 1) + b] = pairs_[a * n + b];
  materials_.push_back(m);
  pairs_ = std::move(grown);
  ++version_;
  for (int a = 0; a <= n; ++a) {
    derive(&pairs_[a * (n + 1) + n], a, n);
    pairs_[n * (n + 1) + a] = pairs_[a * (n + 1) + n];
  }
  return n;
}

void MaterialTable::set_pair(int a, int b, const PairProperties &p) {
  PairProperties q = p;
  derive(&q, a, b);
  pairs_[a * size() + b] = q;
  pairs_[b * size() + a] = q;
  ++version_;
}

int MaterialTable::index(const std::string &name) const {
  for (int i = 0; i < size(); ++i)
    if (materials_[i].name == name) return i;
  return -1;
}

std::vector<std::string> MaterialTable::names() const {
  std::vector<std::string> out;
  for (const auto &m : materials_) out.push_back(m.name);
  return out;
}

PetscErrorCode MaterialTable::from_options(MPI_Comm comm) {
  std::string list = "particle,wall";
  PairProperties defaults;
  PetscFunctionBeginUser;
  materials_.clear();
  pairs_.clear();
  ++version_;
  PetscOptionsBegin(comm, "", "DEM materials", "");
  PetscCall(opt::string(PetscOptionsObject, "-dem_materials",
                        "Comma-separated material names; each has -dem_material_<name>_E, _nu, "
                        "_rho, _rigid",
                        list, &list));
  PetscCall(opt::real(PetscOptionsObject, "-dem_restitution",
                      "Coefficient of restitution of every pair not set by -dem_pair_*",
                      defaults.restitution, &defaults.restitution, opt::Range{0, 1, true, false}));
  PetscCall(opt::real(PetscOptionsObject, "-dem_friction",
                      "Sliding (Coulomb) friction coefficient of every pair not set by -dem_pair_*",
                      defaults.friction, &defaults.friction, opt::NonNegative));
  PetscCall(opt::real(PetscOptionsObject, "-dem_rolling_friction",
                      "Rolling friction coefficient mu_r of every pair not set by -dem_pair_*",
                      defaults.rolling_friction, &defaults.rolling_friction, opt::NonNegative));
  PetscCall(opt::real(PetscOptionsObject, "-dem_cohesion_energy_density",
                      "Cohesion energy density k_cohesion (J/m^3) of every pair not set by "
                      "-dem_pair_*",
                      defaults.cohesion_energy_density, &defaults.cohesion_energy_density,
                      opt::NonNegative));
  const std::vector<std::string> names = split_names(list);
  PetscCheck(!names.empty(), comm, PETSC_ERR_USER_INPUT,
             "Option -dem_materials = '%s' names no material; give names such as particle,wall",
             list.c_str());
  for (const auto &name : names) {
    PetscCheck(index(name) < 0, comm, PETSC_ERR_USER_INPUT,
               "Option -dem_materials = '%s' names material '%s' twice", list.c_str(),
               name.c_str());
    Material m;
    m.name = name;
    const std::string p = "-dem_material_" + name + "_";
    PetscBool rigid = PETSC_FALSE;
    PetscCall(opt::real(PetscOptionsObject, (p + "E").c_str(), "Young's modulus (Pa)",
                        m.youngs_modulus, &m.youngs_modulus, opt::Positive));
    PetscCall(opt::real(PetscOptionsObject, (p + "nu").c_str(), "Poisson's ratio",
                        m.poisson_ratio, &m.poisson_ratio, opt::Range{0, 0.5, false, true}));
    PetscCall(opt::real(PetscOptionsObject, (p + "rho").c_str(), "Density (kg/m^3)", m.density,
                        &m.density, opt::Positive));
    PetscCall(opt::boolean(PetscOptionsObject, (p + "rigid").c_str(),
                           "Undeformable (a rigid wall): adds nothing to the contact compliance",
                           rigid, &rigid));
    m.rigid = rigid;
    add(m, defaults);
  }
  const int n = size();
  for (int a = 0; a < n; ++a)
    for (int b = a; b < n; ++b) {
      PairProperties pp = pair(a, b);
      // Either order of the two names sets the pair; the second spelling is read only if the
      // first is absent, and both are offered in -help.
      for (const std::string &stem : {"-dem_pair_" + names[a] + "_" + names[b] + "_",
                                      "-dem_pair_" + names[b] + "_" + names[a] + "_"}) {
        PetscCall(opt::real(PetscOptionsObject, (stem + "restitution").c_str(),
                            "Restitution coefficient of this pair", pp.restitution,
                            &pp.restitution, opt::Range{0, 1, true, false}));
        PetscCall(opt::real(PetscOptionsObject, (stem + "friction").c_str(),
                            "Sliding friction coefficient of this pair", pp.friction, &pp.friction,
                            opt::NonNegative));
        PetscCall(opt::real(PetscOptionsObject, (stem + "rolling_friction").c_str(),
                            "Rolling friction coefficient of this pair", pp.rolling_friction,
                            &pp.rolling_friction, opt::NonNegative));
        PetscCall(opt::real(PetscOptionsObject, (stem + "cohesion_energy_density").c_str(),
                            "Cohesion energy density of this pair (J/m^3)",
                            pp.cohesion_energy_density, &pp.cohesion_energy_density,
                            opt::NonNegative));
        if (a == b) break;
      }
      set_pair(a, b, pp);
    }
  PetscOptionsEnd();
  PetscFunctionReturn(PETSC_SUCCESS);
}

}  // namespace talus::dem
