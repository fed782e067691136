// A scene builds the models a simulation needs (fluid, particles, coupling) from options and
// advances them together; the run driver (src/app/run.cpp) owns the time loop, the time series,
// the progress line and the snapshot schedule. Scenes are chosen with -scene NAME from the
// registry filled by src/scene/scene_list.def (one line per scene).
#pragma once
#include <petscsys.h>
#include <petscviewer.h>

#include <memory>
#include <string>
#include <vector>

#include "talus/core/petsc_compat.hpp"
#include "talus/core/registry.hpp"

namespace talus::scene {

// What every scene is told by the driver.
struct RunContext {
  MPI_Comm comm = MPI_COMM_WORLD;
  std::string output_dir = "output";
  PetscReal t_final = 1.0;
  PetscReal dt_max = 1.0;
  // -restart is given: set-up may skip work the checkpoint replaces (a deposition) and must
  // not overwrite the outputs the restarted run continues (load_checkpoint reopens them).
  bool restarting = false;
};

// The largest stable step from the current state and which limit sets it ("advective CFL",
// "viscous", "DEM contact time"), for messages.
struct StepLimit {
  PetscReal dt = PETSC_MAX_REAL;
  std::string reason = "none";
};

class Scene {
 public:
  virtual ~Scene() = default;
  // Reads the scene's options, builds its models and the initial state.
  virtual PetscErrorCode setup(const RunContext &ctx) = 0;
  virtual PetscErrorCode stable_step(StepLimit *limit) = 0;
  // Advances from t to t + dt. A NaN or a failed solve stops the run with the step, the field
  // and the place.
  virtual PetscErrorCode step(PetscReal t, PetscReal dt) = 0;
  // Time-series columns after t and dt, and their values for the step just taken (collective;
  // the same on every rank).
  virtual std::vector<std::string> series_columns() const = 0;
  virtual PetscErrorCode series_values(std::vector<PetscReal> *values) = 0;
  // A few "name value" pairs for the progress line (CFL, solver iterations, particle count).
  virtual PetscErrorCode progress(std::string *line) = 0;
  virtual PetscErrorCode write_snapshot(PetscInt index, PetscReal t) = 0;
  // Final outputs (profiles, centre lines) at the end of the run.
  virtual PetscErrorCode finish(PetscReal t) = 0;

  // Checkpoint and restart: a scene that overrides these saves into (and restores from) an
  // open HDF5 viewer everything needed to continue the run bit for bit: fields, bodies,
  // contact history, random generator states, counters. The driver saves time and step.
  virtual bool supports_checkpoint() const { return false; }
  // Identifies the configuration (scene, grid, templates, materials); a checkpoint written
  // with another signature is refused at restart.
  virtual std::string checkpoint_signature() const { return ""; }
  virtual PetscErrorCode save_checkpoint(PetscViewer hdf5) {
    return PetscError(PETSC_COMM_SELF, __LINE__, "save_checkpoint", __FILE__, PETSC_ERR_SUP,
                      PETSC_ERROR_INITIAL, "This scene cannot write checkpoints");
  }
  virtual PetscErrorCode load_checkpoint(PetscViewer hdf5) {
    return PetscError(PETSC_COMM_SELF, __LINE__, "load_checkpoint", __FILE__, PETSC_ERR_SUP,
                      PETSC_ERROR_INITIAL, "This scene cannot read checkpoints");
  }
};

using SceneRegistry = Registry<Scene>;
const SceneRegistry &scenes();

}  // namespace talus::scene
