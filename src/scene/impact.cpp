// Scene `impact`: single spheres against a plane wall, the particle-impact benchmarks of Chung &
// Ooi (2011, Granular Matter 13, "Benchmark tests for verifying discrete element modelling
// codes at particle impact level"). One sphere per incident angle, side by side far enough
// apart never to touch, all hitting the plane z = 0 (normal +z) at the same speed; each starts
// touching the wall, so its contact begins at t = 0.
//
// Options: -impact_speed |v| (m/s); -impact_angle a1,a2,... incident angles from the wall
// normal (degrees); -impact_radius (m); -impact_spin initial angular velocity about y (rad/s);
// the sphere is of material "particle" and the wall of material "wall" (-dem_materials and
// -dem_material_* options); contact models by -dem_contact_model etc. (include/talus/dem/system.hpp).
// Output: spheres/bodies snapshots (include/talus/dem/output.hpp) and impact.csv in
// -output_dir, one row per angle:
//   angle_deg,vn_in,vt_in,vn_out,vt_out,omega_out,contact_time,max_overlap,max_normal_force
// velocities of the centre along the wall normal (vn, negative towards the wall) and along the
// wall (vt, in the x direction of the tangential incidence), omega about y (positive = the
// rolling sense of motion in +x), contact time from the crossings of zero overlap
// (interpolated linearly within the step), SI units. Rebound values are those when the sphere
// leaves the wall; the run's -t_final must cover the contact.
// One rank only (a few spheres that never meet; more ranks are refused with a message).
// Case: cases/verification/impact/impact.opts (Chung & Ooi Test 4). Checks:
// tests/verification/impact_check.cpp.
#include <cmath>

#include "talus/core/options.hpp"
#include "talus/dem/output.hpp"
#include "talus/dem/system.hpp"
#include "talus/io/csv.hpp"
#include "talus/scene/dem_step_limit.hpp"
#include "talus/scene/scene.hpp"

namespace talus::scene {

namespace {

using dem::Vec3;

class ImpactScene final : public Scene {
 public:
  PetscErrorCode setup(const RunContext &ctx) override {
    std::vector<PetscReal> angles{0.0};
    PetscFunctionBeginUser;
    ctx_ = ctx;
    PetscCall(dem_.setup_from_options(ctx.comm));
    PetscCall(output_.setup(ctx.comm, ctx.output_dir));
    PetscOptionsBegin(ctx.comm, "", "Impact scene", "");
    PetscCall(opt::real(PetscOptionsObject, "-impact_speed", "Impact speed |v| (m/s)", speed_,
                        &speed_, opt::Positive));
    PetscCall(opt::real_vector(PetscOptionsObject, "-impact_angle",
                               "Incident angles from the wall normal (degrees), one sphere each",
                               angles, &angles, opt::Range{0.0, 90.0, false, true}));
    PetscCall(opt::real(PetscOptionsObject, "-impact_radius", "Sphere radius (m)", radius_,
                        &radius_, opt::Positive));
    PetscCall(opt::real(PetscOptionsObject, "-impact_spin",
                        "Initial angular velocity about y (rad/s)", spin_, &spin_));
    PetscOptionsEnd();
    const int particle = dem_.materials().index("particle"), wall = dem_.materials().index("wall");
    PetscCheck(particle >= 0 && wall >= 0, ctx.comm, PETSC_ERR_USER_INPUT,
               "The impact scene needs materials named 'particle' and 'wall' in -dem_materials");
    PetscCheck(dem_.walls().empty(), ctx.comm, PETSC_ERR_USER_INPUT,
               "The impact scene makes its own wall (the plane z = 0); remove -dem_walls");
    dem_.walls().push_back(dem::make_plane_wall("impact", wall, Vec3::Zero(), Vec3::UnitZ()));
    PetscMPIInt size;
    PetscCallMPI(MPI_Comm_size(ctx.comm, &size));
    // A few independent spheres: nothing to share among ranks, so no halo is built.
    PetscCheck(size == 1, ctx.comm, PETSC_ERR_USER_INPUT,
               "The impact scene runs its %zu sphere(s) on one rank; run it with mpiexec -n 1 "
               "(now %d ranks).",
               angles.size(), (int)size);
    for (std::size_t k = 0; k < angles.size(); ++k) {
      Track t;
      t.angle = angles[k];
      const PetscReal a = angles[k] * M_PI / 180.0;
      t.vn_in = -speed_ * std::cos(a);
      t.vt_in = speed_ * std::sin(a);
      tracks_.push_back(t);
      dem::NewBody nb;
      nb.id = static_cast<std::int64_t>(k);
      nb.material = particle;
      nb.diameter = 2.0 * radius_;
      nb.density = dem_.materials().material(particle).density;
      nb.position = Vec3(10.0 * radius_ * k, 0.0, radius_);
      nb.velocity = Vec3(t.vt_in, 0.0, t.vn_in);
      nb.angular_velocity = Vec3(0.0, spin_, 0.0);
      PetscCall(dem_.particles().add_body(nb));
    }
    PetscFunctionReturn(PETSC_SUCCESS);
  }

  PetscErrorCode stable_step(StepLimit *limit) override { return dem_step_limit(dem_, limit); }

  PetscErrorCode step(PetscReal t, PetscReal dt) override {
    PetscFunctionBeginUser;
    PetscCall(dem_.step(dt));
    const dem::Bodies &b = dem_.particles().bodies();
    for (PetscInt i = 0; i < dem_.particles().owned_bodies(); ++i) {
      Track &tr = tracks_[b.id[i]];
      if (tr.done) continue;
      const PetscReal overlap = radius_ - b.position[i].z();
      tr.max_overlap = std::max(tr.max_overlap, overlap);
      tr.max_force = std::max(tr.max_force, b.force[i].z());
      if (overlap <= 0) {
        // Left the wall during this step: interpolate the crossing of zero overlap.
        const PetscReal previous = tr.last_overlap;
        tr.contact_time = t + dt * previous / (previous - overlap);
        tr.vn_out = b.velocity[i].z();
        tr.vt_out = b.velocity[i].x();
        tr.omega_out = b.angular_velocity[i].y();
        tr.done = true;
      }
      tr.last_overlap = overlap;
    }
    PetscFunctionReturn(PETSC_SUCCESS);
  }

  std::vector<std::string> series_columns() const override {
    return {"wall_contacts", "max_overlap", "max_normal_force", "kinetic_energy"};
  }
  PetscErrorCode series_values(std::vector<PetscReal> *values) override {
    PetscFunctionBeginUser;
    const auto &s = dem_.contact_stats();
    PetscReal v[4] = {(PetscReal)s.wall_contacts, s.max_overlap, s.max_normal_force,
                      dem_.kinetic_energy()};
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, v, 4, MPIU_REAL, MPI_MAX, ctx_.comm));
    values->assign(v, v + 4);
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  PetscErrorCode progress(std::string *line) override {
    PetscFunctionBeginUser;
    *line = "wall contacts " + std::to_string(dem_.contact_stats().wall_contacts);
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  PetscErrorCode write_snapshot(PetscInt index, PetscReal t) override {
    PetscFunctionBeginUser;
    PetscCall(output_.write(index, t, dem_.particles()));
    PetscFunctionReturn(PETSC_SUCCESS);
  }

  PetscErrorCode finish(PetscReal t) override {
    PetscFunctionBeginUser;
    for (const Track &tr : tracks_)
      PetscCheck(tr.done, ctx_.comm, PETSC_ERR_USER_INPUT,
                 "The sphere at incidence %.2f deg is still touching the wall at t = %g s; raise "
                 "-t_final so the contact can end",
                 (double)tr.angle, (double)t);
    std::vector<std::vector<PetscReal>> columns(9);
    for (const Track &tr : tracks_) {
      const PetscReal row[9] = {tr.angle,     tr.vn_in,     tr.vt_in,        tr.vn_out,  tr.vt_out,
                                tr.omega_out, tr.contact_time, tr.max_overlap, tr.max_force};
      for (int c = 0; c < 9; ++c) columns[c].push_back(row[c]);
    }
    PetscCall(io::write_csv(ctx_.comm, ctx_.output_dir + "/impact.csv",
                            {"angle_deg", "vn_in", "vt_in", "vn_out", "vt_out", "omega_out",
                             "contact_time", "max_overlap", "max_normal_force"},
                            columns));
    PetscFunctionReturn(PETSC_SUCCESS);
  }

 private:
  struct Track {
    PetscReal angle = 0, vn_in = 0, vt_in = 0, vn_out = 0, vt_out = 0, omega_out = 0;
    PetscReal contact_time = 0, max_overlap = 0, max_force = 0, last_overlap = 0;
    bool done = false;
  };
  RunContext ctx_;
  dem::DemSystem dem_;
  dem::ParticleOutput output_;
  PetscReal speed_ = 3.9, radius_ = 2.5e-3, spin_ = 0.0;
  std::vector<Track> tracks_;
};

}  // namespace

std::unique_ptr<Scene> make_impact() { return std::make_unique<ImpactScene>(); }

}  // namespace talus::scene
