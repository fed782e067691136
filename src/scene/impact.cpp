// Scene `impact`: single spheres against a plane wall or against a second sphere, the
// particle-impact benchmarks of Chung & Ooi (2011, Granular Matter 13, "Benchmark tests for
// verifying discrete element modelling codes at particle impact level"). One projectile per
// incident case, the cases side by side far enough apart never to touch; each projectile
// starts touching its target, so the contact begins at t = 0.
//   -impact_target wall: the projectile hits the plane z = 0 (normal +z, material "wall");
//   -impact_target sphere: it hits a sphere of its own size and material resting below it
//     (centres on the z axis of the case at first touch); the target is free to move.
//
// Options: -impact_target wall|sphere; -impact_angle a1,a2,... incident angles from the
// normal (degrees, in [0, 90)); -impact_speed |v| (m/s) of every projectile, or instead
// -impact_normal_speed v_n > 0 (m/s; default 0, off): every projectile arrives with this
// normal speed and the tangential speed v_n tan(angle) (Chung & Ooi's tests at constant normal
// velocity; giving both is refused); -impact_spin w1,w2,... initial angular velocity of the projectile about y
// (rad/s, positive = the rolling sense of motion in +x); -impact_radius (m). -impact_angle and
// -impact_spin give one value per case, or a single value for every case (lists of different
// lengths above one are refused). The spheres are of material "particle"
// (-dem_materials and -dem_material_* options); contact models by -dem_contact_model etc.
// (include/talus/dem/system.hpp).
// Output: spheres/bodies snapshots (include/talus/dem/output.hpp) and impact.csv in
// -output_dir, one row per case:
//   angle_deg,vn_in,vt_in,vn_out,vt_out,omega_out,contact_time,max_overlap,max_normal_force
// and, when a case sets -impact_spin, a last column omega_in (so the spin-free header stays the
// one issue 3 specifies);
// velocities of the projectile's centre along the normal at first touch (vn, negative towards
// the target) and along x (vt, the direction of the tangential incidence), relative to the
// target's centre for a sphere target; omega of the projectile about y; contact time from the
// crossings of zero overlap (interpolated linearly within the step); maximum normal force on
// the projectile along the line of centres; SI units. Rebound values are those when the
// contact ends; the run's -t_final must cover the contact.
// One rank only (a few spheres that never meet another case; more ranks are refused).
// Checkpoints: the spheres with their contact history, each case's track and the DEM system's
// words (restart test: tests/cases/restart.cmake, impact).
// Cases: cases/verification/impact/*.opts (Chung & Ooi Test 4, Test 5, the wall and
// sphere-sphere tests at varying spin, the sphere-sphere oblique test), run with both contact
// laws by tests/cases/dem.cmake. Checks: tests/verification/impact_check.cpp.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <span>

#include "talus/core/options.hpp"
#include "talus/dem/output.hpp"
#include "talus/dem/system.hpp"
#include "talus/io/csv.hpp"
#include "talus/parallel/dem_checkpoint.hpp"
#include "talus/parallel/particle_checkpoint.hpp"
#include "talus/scene/dem_step_limit.hpp"
#include "talus/scene/scene.hpp"

namespace talus::scene {

namespace {

using dem::Vec3;

class ImpactScene final : public Scene {
 public:
  PetscErrorCode setup(const RunContext &ctx) override {
    std::vector<PetscReal> angles{0.0}, spins{0.0};
    std::string target = "wall";
    PetscBool speed_set = PETSC_FALSE;
    PetscReal normal_speed = 0.0;
    PetscFunctionBeginUser;
    ctx_ = ctx;
    PetscCall(dem_.setup_from_options(ctx.comm));
    PetscCall(output_.setup(ctx.comm, ctx.output_dir));
    PetscOptionsBegin(ctx.comm, "", "Impact scene", "");
    PetscCall(opt::choice(PetscOptionsObject, "-impact_target",
                          "What the projectiles hit: the plane z = 0 or a resting sphere",
                          {"wall", "sphere"}, target, &target));
    PetscCall(opt::real(PetscOptionsObject, "-impact_speed", "Impact speed |v| (m/s)", speed_,
                        &speed_, opt::Positive, &speed_set));
    PetscCall(opt::real(PetscOptionsObject, "-impact_normal_speed",
                        "Normal impact speed of every case, tangential speed v_n tan(angle) "
                        "(m/s; instead of -impact_speed; 0: off)",
                        normal_speed, &normal_speed, opt::NonNegative));
    PetscCall(opt::real_vector(PetscOptionsObject, "-impact_angle",
                               "Incident angles from the normal (degrees), one per case",
                               angles, &angles, opt::Range{0.0, 90.0, false, true}));
    PetscCall(opt::real(PetscOptionsObject, "-impact_radius", "Sphere radius (m)", radius_,
                        &radius_, opt::Positive));
    PetscCall(opt::real_vector(PetscOptionsObject, "-impact_spin",
                               "Initial angular velocity of the projectile about y (rad/s), "
                               "one per case",
                               spins, &spins));
    PetscOptionsEnd();
    const bool normal_set = normal_speed > 0;
    PetscCheck(!(speed_set && normal_set), ctx.comm, PETSC_ERR_USER_INPUT,
               "Options -impact_speed and -impact_normal_speed are both given; give one of them "
               "(|v| at every angle, or the normal speed with v_t = v_n tan(angle))");
    PetscCheck(angles.size() == spins.size() || angles.size() == 1 || spins.size() == 1,
               ctx.comm, PETSC_ERR_USER_INPUT,
               "Options -impact_angle and -impact_spin give %zu and %zu values; give one value "
               "per case in each, or a single value for every case",
               angles.size(), spins.size());
    sphere_target_ = target == "sphere";
    const int particle = dem_.materials().index("particle"), wall = dem_.materials().index("wall");
    PetscCheck(particle >= 0 && (sphere_target_ || wall >= 0), ctx.comm, PETSC_ERR_USER_INPUT,
               "The impact scene needs a material named 'particle'%s in -dem_materials",
               sphere_target_ ? "" : " and, with -impact_target wall, one named 'wall'");
    PetscCheck(dem_.walls().empty(), ctx.comm, PETSC_ERR_USER_INPUT,
               "The impact scene makes its own target; remove -dem_walls");
    if (!sphere_target_)
      dem_.walls().push_back(dem::make_plane_wall("impact", wall, Vec3::Zero(), Vec3::UnitZ()));
    const std::size_t cases = std::max(angles.size(), spins.size());
    PetscMPIInt size;
    PetscCallMPI(MPI_Comm_size(ctx.comm, &size));
    // A few independent spheres: nothing to share among ranks, so no halo is built.
    PetscCheck(size == 1, ctx.comm, PETSC_ERR_USER_INPUT,
               "The impact scene runs its %zu sphere(s) on one rank; run it with mpiexec -n 1 "
               "(now %d ranks).",
               cases, (int)size);
    for (std::size_t k = 0; k < cases; ++k) {
      Track t;
      t.angle = angles[angles.size() == 1 ? 0 : k];
      t.omega_in = spins[spins.size() == 1 ? 0 : k];
      const PetscReal a = t.angle * M_PI / 180.0;
      t.vn_in = normal_set ? -normal_speed : -speed_ * std::cos(a);
      t.vt_in = normal_set ? normal_speed * std::tan(a) : speed_ * std::sin(a);
      tracks_.push_back(t);
      // Cases 10 radii apart along x; a sphere target sits below its projectile.
      const Vec3 touch(10.0 * radius_ * k * (sphere_target_ ? 2 : 1), 0.0, 0.0);
      dem::NewBody nb;
      nb.id = static_cast<std::int64_t>(sphere_target_ ? 2 * k : k);
      nb.material = particle;
      nb.diameter = 2.0 * radius_;
      nb.density = dem_.materials().material(particle).density;
      nb.position = touch + Vec3(0.0, 0.0, radius_);
      nb.velocity = Vec3(t.vt_in, 0.0, t.vn_in);
      nb.angular_velocity = Vec3(0.0, t.omega_in, 0.0);
      PetscCall(dem_.particles().add_body(nb));
      if (sphere_target_) {
        dem::NewBody still = nb;
        still.id = nb.id + 1;
        still.position = touch - Vec3(0.0, 0.0, radius_);
        still.velocity = Vec3::Zero();
        still.angular_velocity = Vec3::Zero();
        PetscCall(dem_.particles().add_body(still));
      }
    }
    PetscFunctionReturn(PETSC_SUCCESS);
  }

  PetscErrorCode stable_step(StepLimit *limit) override { return dem_step_limit(dem_, limit); }

  PetscErrorCode step(PetscReal t, PetscReal dt) override {
    PetscFunctionBeginUser;
    PetscCall(dem_.step(dt));
    const dem::Bodies &b = dem_.particles().bodies();
    const PetscInt n = dem_.particles().owned_bodies();
    // Bodies are held by id: the DEM may re-order its rows.
    row_of_id_.resize(n);
    for (PetscInt i = 0; i < n; ++i) row_of_id_[b.id[i]] = i;
    for (std::size_t k = 0; k < tracks_.size(); ++k) {
      Track &tr = tracks_[k];
      if (tr.done) continue;
      const PetscInt p = row_of_id_[sphere_target_ ? 2 * k : k];
      Vec3 gap = b.position[p], velocity = b.velocity[p];  // from the target's centre
      if (sphere_target_) {
        const PetscInt q = row_of_id_[2 * k + 1];
        gap -= b.position[q];
        velocity -= b.velocity[q];
      } else {
        gap.x() = 0.0;  // the wall: only the height matters
      }
      const PetscReal reach = sphere_target_ ? 2.0 * radius_ : radius_;
      const PetscReal overlap = reach - gap.norm();
      tr.max_overlap = std::max(tr.max_overlap, overlap);
      tr.max_force = std::max(tr.max_force, b.force[p].dot(gap.normalized()));
      if (overlap <= 0) {
        // Left the target during this step: interpolate the crossing of zero overlap.
        const PetscReal previous = tr.last_overlap;
        tr.contact_time = t + dt * previous / (previous - overlap);
        tr.vn_out = velocity.z();
        tr.vt_out = velocity.x();
        tr.omega_out = b.angular_velocity[p].y();
        tr.done = true;
      }
      tr.last_overlap = overlap;
    }
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  std::vector<std::string> series_columns() const override {
    return {"contacts", "max_overlap", "max_normal_force", "kinetic_energy"};
  }
  PetscErrorCode series_values(std::vector<PetscReal> *values) override {
    PetscFunctionBeginUser;
    const auto &s = dem_.contact_stats();
    PetscReal v[4] = {(PetscReal)(s.wall_contacts + s.sphere_contacts), s.max_overlap, s.max_normal_force,
                      dem_.kinetic_energy()};
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, v, 4, MPIU_REAL, MPI_MAX, ctx_.comm));
    values->assign(v, v + 4);
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  PetscErrorCode progress(std::string *line) override {
    PetscFunctionBeginUser;
    const auto &s = dem_.contact_stats();
    *line = "contacts " + std::to_string(s.wall_contacts + s.sphere_contacts);
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  PetscErrorCode write_snapshot(PetscInt index, PetscReal t) override {
    PetscFunctionBeginUser;
    PetscCall(output_.write(index, t, dem_.particles()));
    PetscFunctionReturn(PETSC_SUCCESS);
  }

  bool supports_checkpoint() const override { return true; }
  std::string checkpoint_signature() const override {
    char text[96];
    std::snprintf(text, sizeof text, "impact target=%s cases=%zu radius=%.17g",
                  sphere_target_ ? "sphere" : "wall", tracks_.size(), (double)radius_);
    return text;
  }
  // The spheres with their contact history (particle_checkpoint.hpp), then as counters each
  // case's track (incidence, maxima, last overlap, rebound values once done) and the DEM
  // system's words (sort counter, the wall).
  PetscErrorCode save_checkpoint(PetscViewer hdf5) override {
    parallel::ParticleExtras extras;
    PetscFunctionBeginUser;
    for (const Track &tr : tracks_) {
      const std::array<PetscReal, kTrackWords> w = tr.words();
      extras.counters.insert(extras.counters.end(), w.begin(), w.end());
    }
    const std::vector<PetscReal> system = dem_.checkpoint_words();
    extras.counters.insert(extras.counters.end(), system.begin(), system.end());
    PetscCall(parallel::save_particles(hdf5, dem_.particles(), &dem_.contact_history(), extras));
    dem_.particles().mark_layout_changed();  // the neighbour list rebuilds, as after a restart
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  PetscErrorCode load_checkpoint(PetscViewer hdf5) override {
    parallel::ParticleExtras extras;
    const parallel::Decomposition one_rank;  // the scene runs on one rank: nothing migrates
    PetscFunctionBeginUser;
    PetscCall(parallel::discard_bodies(dem_));
    PetscCall(parallel::load_particles(hdf5, one_rank, dem_.particles(), &dem_.contact_history(), &extras));
    const std::size_t track_words = kTrackWords * tracks_.size();
    PetscCheck(extras.counters.size() == track_words + dem_.checkpoint_word_count(), ctx_.comm,
               PETSC_ERR_FILE_UNEXPECTED,
               "The impact checkpoint holds %zu counters, this run needs %zu; restart with the "
               "options of the checkpointed run.",
               extras.counters.size(), track_words + dem_.checkpoint_word_count());
    for (std::size_t k = 0; k < tracks_.size(); ++k)
      tracks_[k].restore(std::span<const PetscReal>(extras.counters).subspan(kTrackWords * k, kTrackWords));
    PetscCall(dem_.restore_checkpoint_words(std::span<const PetscReal>(extras.counters).subspan(track_words)));
    dem_.forces_restored();
    PetscFunctionReturn(PETSC_SUCCESS);
  }

  PetscErrorCode finish(PetscReal t) override {
    PetscFunctionBeginUser;
    // A run cut short by -max_steps (to continue with -restart) has no rebound values yet.
    if (t < ctx_.t_final * (1 - 1e-12)) {
      PetscCall(PetscPrintf(ctx_.comm, "impact.csv not written: the run stopped at t = %g s, before "
                            "-t_final %g s (-max_steps); a restart from its checkpoint continues.\n",
                            (double)t, (double)ctx_.t_final));
      PetscFunctionReturn(PETSC_SUCCESS);
    }
    for (const Track &tr : tracks_)
      PetscCheck(tr.done, ctx_.comm, PETSC_ERR_USER_INPUT,
                 "The sphere at incidence %.2f deg (spin %g rad/s) is still touching its target "
                 "at t = %g s; raise -t_final so the contact can end",
                 (double)tr.angle, (double)tr.omega_in, (double)t);
    const bool spun = std::any_of(tracks_.begin(), tracks_.end(),
                                  [](const Track &tr) { return tr.omega_in != 0; });
    std::vector<std::string> header{"angle_deg",    "vn_in",       "vt_in",
                                    "vn_out",       "vt_out",      "omega_out",
                                    "contact_time", "max_overlap", "max_normal_force"};
    if (spun) header.push_back("omega_in");
    std::vector<std::vector<PetscReal>> columns(header.size());
    for (const Track &tr : tracks_) {
      const PetscReal row[] = {tr.angle,     tr.vn_in,        tr.vt_in,       tr.vn_out,
                               tr.vt_out,    tr.omega_out,    tr.contact_time, tr.max_overlap,
                               tr.max_force, tr.omega_in};
      for (std::size_t c = 0; c < header.size(); ++c) columns[c].push_back(row[c]);
    }
    PetscCall(io::write_csv(ctx_.comm, ctx_.output_dir + "/impact.csv", header, columns));
    PetscFunctionReturn(PETSC_SUCCESS);
  }

 private:
  static constexpr std::size_t kTrackWords = 12;
  struct Track {
    PetscReal angle = 0, omega_in = 0, vn_in = 0, vt_in = 0, vn_out = 0, vt_out = 0, omega_out = 0;
    PetscReal contact_time = 0, max_overlap = 0, max_force = 0, last_overlap = 0;
    bool done = false;
    std::array<PetscReal, kTrackWords> words() const {
      return {angle,        omega_in,    vn_in,     vt_in,        vn_out,       vt_out,
              omega_out,    contact_time, max_overlap, max_force, last_overlap, done ? 1.0 : 0.0};
    }
    void restore(std::span<const PetscReal> w) {
      PetscReal *fields[] = {&angle,        &omega_in,    &vn_in,     &vt_in,        &vn_out,
                             &vt_out,       &omega_out,   &contact_time, &max_overlap, &max_force,
                             &last_overlap};
      for (std::size_t k = 0; k < std::size(fields); ++k) *fields[k] = w[k];
      done = w[kTrackWords - 1] != 0;
    }
  };
  RunContext ctx_;
  dem::DemSystem dem_;
  dem::ParticleOutput output_;
  PetscReal speed_ = 3.9, radius_ = 2.5e-3;
  bool sphere_target_ = false;
  std::vector<Track> tracks_;
  std::vector<PetscInt> row_of_id_;
};

}  // namespace

std::unique_ptr<Scene> make_impact() { return std::make_unique<ImpactScene>(); }

}  // namespace talus::scene
