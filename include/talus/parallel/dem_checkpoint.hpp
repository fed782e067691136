// The DEM side of a scene's checkpoint, shared by every scene with particles (pour, the coupled
// scenes): the bodies with their contact history (particle_checkpoint.hpp), the insertion's
// random state and counters, the removal's counters and its share of the current transport
// interval, the DEM system's sort counter and wall positions and velocities (moving walls,
// lids: DemSystem::checkpoint_words), and the scene's own counters (appended after those, the same on every rank).
//
// save_dem first migrates and rebuilds the halo, so every body is on its owner in the order a
// restarted run re-creates (load_dem rebuilds the same way after reading): the continued run is
// bit-identical on the same rank count. The uninterrupted run keeps that rebuild too, so a
// checkpoint is part of the trajectory (the restart tests compare against runs that wrote one
// at the same step). On another rank count the removal's per-rank share starts afresh and the
// random streams come from rank 0 (particle_checkpoint.hpp).
// Covered by tests/cases/parallel.cmake (pour) and tests/cases/restart.cmake (coupled scenes).
#pragma once
#include <petscviewer.h>

#include <span>
#include <string>
#include <vector>

#include "talus/dem/insertion.hpp"
#include "talus/dem/removal.hpp"
#include "talus/dem/system.hpp"
#include "talus/parallel/decomposition.hpp"
#include "talus/parallel/dem_exchange.hpp"

namespace talus::parallel {

// The parts of a scene's DEM state a checkpoint holds.
struct DemState {
  dem::DemSystem &dem;
  DemExchange &exchange;
  dem::Insertion &insertion;
  dem::Removal &removal;
};

// The grading the bodies and the insertion counters belong to (diameters and mass fractions of
// the size classes), for the scenes' checkpoint_signature(): another grading is refused.
std::string grading_signature(const dem::Insertion &insertion);

// Removes every body set-up made, with its contact history (this rank), before a restart
// reads the checkpoint's.
PetscErrorCode discard_bodies(dem::DemSystem &dem);

// Collective: writes group /dem; `scene_counters` (the same on every rank) are stored after
// the insertion and removal counters, `scene_rank_words` (this rank's) with the rank states.
PetscErrorCode save_dem(PetscViewer hdf5, DemState state, std::span<const PetscReal> scene_counters,
                        std::span<const PetscReal> scene_rank_words = {});
// Collective: replaces the bodies set-up made by the checkpoint's, restores the insertion and
// removal states, rebuilds the halo and marks the forces as restored; `scene_counters` gets the
// scene's counters back, whose number must be `expected_scene_counters` (else the checkpoint is
// refused with a message).
// `scene_rank_words` (if given) gets this rank's words back on the same rank count, else none.
PetscErrorCode load_dem(PetscViewer hdf5, const Decomposition &decomposition, DemState state,
                        std::size_t expected_scene_counters, std::vector<PetscReal> *scene_counters,
                        std::vector<PetscReal> *scene_rank_words = nullptr);

}  // namespace talus::parallel
