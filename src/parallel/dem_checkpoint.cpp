// The DEM side of a scene's checkpoint (see include/talus/parallel/dem_checkpoint.hpp).
#include "talus/parallel/dem_checkpoint.hpp"

#include <cstdio>
#include <cstring>
#include <numeric>
#include <string>

#include "talus/parallel/particle_checkpoint.hpp"

namespace talus::parallel {

std::string grading_signature(const dem::Insertion &insertion) {
  std::string text = "grading";
  char number[64];  // two %.17g of at most 24 characters each
  const auto &sizes = insertion.sizes();
  for (std::size_t k = 0; k < sizes.size(); ++k) {
    std::snprintf(number, sizeof number, " %.17g:%.17g", (double)sizes.diameters[k],
                  (double)sizes.mass_fractions[k]);
    text += number;
  }
  return text;
}

// Besides the bodies: per rank, the removal's share of the current transport interval (2 words
// per size class), the number of the scene's words and those words, then the insertion's random
// state (text, the same on every rank); global, the insertion counters, the removal counters,
// the DEM system's (builds left before the next re-ordering, the walls' positions and
// velocities: DemSystem::checkpoint_words, taken after the rebuild), then the scene's.
PetscErrorCode save_dem(PetscViewer hdf5, DemState s, std::span<const PetscReal> scene_counters,
                        std::span<const PetscReal> scene_rank_words) {
  ParticleExtras e;
  std::vector<PetscReal> removal;
  PetscFunctionBeginUser;
  PetscCall(initial_rebuild(s.dem, s.exchange, -1));
  std::vector<PetscReal> words = s.removal.rank_state();
  words.push_back(static_cast<PetscReal>(scene_rank_words.size()));
  words.insert(words.end(), scene_rank_words.begin(), scene_rank_words.end());
  const std::string random = s.insertion.random_state();
  e.rank_state.resize(words.size() * sizeof(PetscReal) + random.size());
  std::memcpy(e.rank_state.data(), words.data(), words.size() * sizeof(PetscReal));
  std::memcpy(e.rank_state.data() + words.size() * sizeof(PetscReal), random.data(), random.size());
  e.counters = s.insertion.counters();
  PetscCall(s.removal.counters(&removal));
  e.counters.insert(e.counters.end(), removal.begin(), removal.end());
  const std::vector<PetscReal> system = s.dem.checkpoint_words();
  e.counters.insert(e.counters.end(), system.begin(), system.end());
  e.counters.insert(e.counters.end(), scene_counters.begin(), scene_counters.end());
  PetscCall(save_particles(hdf5, s.dem.particles(), &s.dem.contact_history(), e));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode discard_bodies(dem::DemSystem &dem) {
  auto &particles = dem.particles();
  PetscFunctionBeginUser;
  particles.clear_ghosts();
  std::vector<PetscInt> all(particles.owned_bodies());
  std::iota(all.begin(), all.end(), PetscInt(0));
  const std::vector<std::int64_t> ids(particles.bodies().id.begin(),
                                      particles.bodies().id.begin() + particles.owned_bodies());
  PetscCall(dem.contact_history().erase(ids));
  PetscCall(particles.remove_bodies(all));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode load_dem(PetscViewer hdf5, const Decomposition &decomposition, DemState s,
                        std::size_t expected_scene_counters, std::vector<PetscReal> *scene_counters,
                        std::vector<PetscReal> *scene_rank_words) {
  auto &particles = s.dem.particles();
  MPI_Comm comm = decomposition.comm();
  PetscFunctionBeginUser;
  // Set-up made the initial bodies: the checkpoint replaces them.
  PetscCall(discard_bodies(s.dem));
  ParticleExtras saved;
  bool same_layout = false;
  PetscCall(load_particles(hdf5, decomposition, particles, &s.dem.contact_history(), &saved, &same_layout));

  const std::size_t share_words = s.removal.rank_state().size();
  std::size_t state_words = share_words + 1;  // then the scene's words
  if (saved.rank_state.size() >= state_words * sizeof(PetscReal)) {
    PetscReal scene_words;
    std::memcpy(&scene_words, saved.rank_state.data() + share_words * sizeof(PetscReal), sizeof(PetscReal));
    state_words += static_cast<std::size_t>(scene_words);
  }
  const std::size_t state_bytes = state_words * sizeof(PetscReal);
  const std::size_t insertion_words = s.insertion.counters().size(), removal_words = s.removal.counter_words();
  const std::size_t system_words = s.dem.checkpoint_word_count();
  const std::size_t words = insertion_words + removal_words + system_words + expected_scene_counters;
  PetscCheck(saved.rank_state.size() >= state_bytes && saved.counters.size() == words, comm,
             PETSC_ERR_FILE_UNEXPECTED,
             "The checkpoint holds %zu insertion, removal, DEM and scene counters, but this run with "
             "%zu size classes and %zu walls needs %zu (a checkpoint of other options, or written "
             "before these counters were saved); restart with the options of the checkpointed run.",
             saved.counters.size(), s.insertion.sizes().size(), s.dem.walls().size(), words);
  std::vector<PetscReal> state(state_words);
  std::memcpy(state.data(), saved.rank_state.data(), state_bytes);
  const std::span<const PetscReal> share = std::span<const PetscReal>(state).first(share_words);
  if (scene_rank_words) {
    scene_rank_words->clear();
    if (same_layout) scene_rank_words->assign(state.begin() + share_words + 1, state.end());
  }
  const std::span<const PetscReal> counters(saved.counters);
  PetscCall(s.insertion.restore(std::string(reinterpret_cast<const char *>(saved.rank_state.data()) + state_bytes,
                                            saved.rank_state.size() - state_bytes),
                                counters.first(insertion_words)));
  PetscCall(s.removal.restore(counters.subspan(insertion_words, removal_words),
                              same_layout ? share : std::span<const PetscReal>()));
  const auto rest = counters.last(expected_scene_counters);
  scene_counters->assign(rest.begin(), rest.end());
  PetscCall(initial_rebuild(s.dem, s.exchange, -1));
  PetscCall(s.dem.restore_checkpoint_words(counters.subspan(insertion_words + removal_words, system_words)));
  s.dem.forces_restored();
  PetscFunctionReturn(PETSC_SUCCESS);
}

}  // namespace talus::parallel
