// The fluid's part of a checkpoint (see include/talus/flow/fluid.hpp, "Checkpoint"): the
// fields as datasets of group /flow in PETSc's natural order (any rank count reads them), the
// counters and diagnostics as attributes of /flow. Covered by tests/cases/restart.cmake.
#include <petscviewerhdf5.h>

#include <cstdio>

#include "talus/flow/fluid.hpp"

namespace talus::flow {

namespace {

constexpr const char *group = "/flow";

// The attributes of /flow holding reals, in the order of Fluid's real state below.
constexpr const char *real_names[8] = {"dt_prev", "cfl",    "divergence_max", "kinetic_energy",
                                       "nu_max",  "max_speed_x", "max_speed_y", "max_speed_z"};

// Views or loads `v` as dataset `name` of the current group; the Vec then gets its own name
// back (the snapshot writers use it).
template <class Operation>
PetscErrorCode under_name(Vec v, const std::string &name, Operation operation) {
  const char *current;
  PetscFunctionBeginUser;
  PetscCall(PetscObjectGetName(reinterpret_cast<PetscObject>(v), &current));
  const std::string own = current;
  PetscCall(PetscObjectSetName(reinterpret_cast<PetscObject>(v), name.c_str()));
  PetscCall(operation(v));
  PetscCall(PetscObjectSetName(reinterpret_cast<PetscObject>(v), own.c_str()));
  PetscFunctionReturn(PETSC_SUCCESS);
}

}  // namespace

std::string Fluid::checkpoint_signature() const {
  char text[256];
  const auto &n = grid_->cells();
  const auto &o = grid_->origin(), &l = grid_->length();
  std::snprintf(text, sizeof text,
                "grid %" PetscInt_FMT "x%" PetscInt_FMT "x%" PetscInt_FMT
                " origin %.17g,%.17g,%.17g length %.17g,%.17g,%.17g periodic %d%d%d",
                n[0], n[1], n[2], (double)o[0], (double)o[1], (double)o[2], (double)l[0],
                (double)l[1], (double)l[2], (int)grid_->periodic(0), (int)grid_->periodic(1),
                (int)grid_->periodic(2));
  return text;
}

Fluid::CheckpointFields Fluid::checkpoint_fields() const {
  return {{{"u", u_[0]},
          {"v", u_[1]},
          {"w", u_[2]},
          {"rhs_old_u", rhs_old_[0]},
          {"rhs_old_v", rhs_old_[1]},
          {"rhs_old_w", rhs_old_[2]},
          {"pressure", phi_},
          {"fluid_fraction", eps_},
          {"fluid_fraction_old", eps_old_},
          {"density", rho_},
          {"viscosity", mu_},
          {"eddy_viscosity", nu_t_},
          {"effective_viscosity", mu_eff_},
          {"momentum_source", source_},
          {"drag_coefficient", drag_}}};
}

PetscErrorCode Fluid::save_checkpoint(PetscViewer hdf5) const {
  PetscFunctionBeginUser;
  PetscCall(PetscViewerHDF5PushGroup(hdf5, group));
  for (const auto &[name, vec] : checkpoint_fields())
    PetscCall(under_name(vec, name, [&](Vec v) { return VecView(v, hdf5); }));
  PetscCall(PetscViewerHDF5PopGroup(hdf5));
  const std::string signature = checkpoint_signature();
  const PetscInt flags[2] = {has_source_ ? 1 : 0, has_drag_ ? 1 : 0};
  const PetscReal reals[8] = {dt_prev_,       cfl_,           divergence_max_, kinetic_energy_,
                              nu_max_,        max_speed_[0],  max_speed_[1],   max_speed_[2]};
  PetscCall(PetscViewerHDF5WriteAttribute(hdf5, group, "signature", PETSC_STRING, signature.c_str()));
  PetscCall(PetscViewerHDF5WriteAttribute(hdf5, group, "step", PETSC_INT, &step_));
  PetscCall(PetscViewerHDF5WriteAttribute(hdf5, group, "has_source", PETSC_INT, &flags[0]));
  PetscCall(PetscViewerHDF5WriteAttribute(hdf5, group, "has_drag", PETSC_INT, &flags[1]));
  for (int k = 0; k < 8; ++k)
    PetscCall(PetscViewerHDF5WriteAttribute(hdf5, group, real_names[k], PETSC_REAL, &reals[k]));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Fluid::load_checkpoint(PetscViewer hdf5) {
  MPI_Comm comm = grid_->comm();
  PetscBool has = PETSC_FALSE;
  char *saved = nullptr;
  PetscFunctionBeginUser;
  PetscCall(PetscViewerHDF5HasAttribute(hdf5, group, "signature", &has));
  PetscCheck(has, comm, PETSC_ERR_FILE_UNEXPECTED,
             "The checkpoint holds no fluid fields (/flow is missing): it was written by a scene "
             "without a fluid; restart with the scene that wrote it.");
  PetscCall(PetscViewerHDF5ReadAttribute(hdf5, group, "signature", PETSC_STRING, nullptr, &saved));
  const std::string signature = saved;
  PetscCall(PetscFree(saved));
  PetscCheck(signature == checkpoint_signature(), comm, PETSC_ERR_FILE_UNEXPECTED,
             "The checkpoint's fluid fields belong to another grid (saved [%s], this run [%s]): "
             "restart with the grid options that wrote it.",
             signature.c_str(), checkpoint_signature().c_str());
  PetscCall(PetscViewerHDF5PushGroup(hdf5, group));
  for (const auto &[name, vec] : checkpoint_fields()) {
    PetscCall(PetscViewerHDF5HasDataset(hdf5, name, &has));
    PetscCheck(has, comm, PETSC_ERR_FILE_UNEXPECTED,
               "The checkpoint's fluid field /flow/%s is missing: the file is corrupt or from "
               "another Talus; use an earlier checkpoint.",
               name);
    PetscCall(under_name(vec, name, [&](Vec v) { return VecLoad(v, hdf5); }));
  }
  PetscCall(PetscViewerHDF5PopGroup(hdf5));
  PetscInt flags[2];
  PetscReal reals[8];
  PetscCall(PetscViewerHDF5ReadAttribute(hdf5, group, "step", PETSC_INT, nullptr, &step_));
  PetscCall(PetscViewerHDF5ReadAttribute(hdf5, group, "has_source", PETSC_INT, nullptr, &flags[0]));
  PetscCall(PetscViewerHDF5ReadAttribute(hdf5, group, "has_drag", PETSC_INT, nullptr, &flags[1]));
  for (int k = 0; k < 8; ++k)
    PetscCall(PetscViewerHDF5ReadAttribute(hdf5, group, real_names[k], PETSC_REAL, nullptr, &reals[k]));
  has_source_ = flags[0] != 0;
  has_drag_ = flags[1] != 0;
  dt_prev_ = reals[0];
  cfl_ = reals[1];
  divergence_max_ = reals[2];
  kinetic_energy_ = reals[3];
  nu_max_ = reals[4];
  max_speed_ = {reals[5], reals[6], reals[7]};
  PetscReal lowest, lowest_old;
  PetscCall(VecMin(eps_, nullptr, &lowest));
  PetscCall(VecMin(eps_old_, nullptr, &lowest_old));
  porous_ = lowest < 1 || lowest_old < 1;
  initialized_ = true;
  PetscFunctionReturn(PETSC_SUCCESS);
}

}  // namespace talus::flow
