// Statistics of a sheared granular bed, the quantities the Couette segregation paper reports
// (../shared/papers/004, Sec. 2.3, Figs. 2-4): profiles against height averaged over the plane
// and over time, the mean height of each size class against time, trajectories of tracked
// grains, and the Shields and Reynolds numbers of the lid-driven flow over the bed.
//
// Profiles (BedProfiles). The height range [z_lo, z_hi] is cut into n equal bins of height dz.
// Each grain (a sphere of volume-equivalent diameter d, centre height z_c, radius r = d/2) puts
// into bin [z0, z1] the EXACT volume of its slice between the two planes,
//     V(z0, z1) = pi [ r^2 s - s^3 / 3 ]_{s = max(z0 - z_c, -r)}^{min(z1 - z_c, r)},
// so the bins of one grain add up to pi d^3 / 6 (the parts outside [z_lo, z_hi] are counted in
// the end bins: no volume is lost), and a sample's profile integrates to the total grain volume:
//     sum_b phi_b A dz = sum_p V_p           (A = plane area of the bed, Lx Ly).
// Packing fraction   phi_b = sum_samples sum_p V_pb / (N_samples A dz), also per size class;
// solid velocity     u_b = sum_samples sum_p V_pb u_x,p / sum_samples sum_p V_pb (volume
//                    weighted: the velocity of the solid phase in the bin; NaN without grains).
// Clumps are binned as spheres of their volume-equivalent diameter (the scene uses spheres).
//
// Bed surface (bed_surface_height): the packing fraction of the bulk is the mean of the bins in
// the middle half [z_top / 4, 3 z_top / 4] of the filled height z_top (the top of the highest
// non-empty bin): away from the wall layering at the floor and from the surface; the surface is
// the highest height where the profile, read downwards and interpolated linearly between bin
// centres, reaches half the bulk value.
//
// Couette numbers (couette_numbers), as the paper defines them (Sec. 2.3): over a bed whose
// surface is h_f below a lid moving at u_lid, the clear liquid carries the linear Couette
// profile, so the bed shear stress is tau_b = rho_f nu u_lid / h_f, and
//     Re    = u_lid h_f / nu,     theta = tau_b / ((rho_p - rho_f) g d).
// Hand values (tests): u_lid 0.083 m/s, nu 6e-4 m^2/s, rho_f 1400, rho_p 2500, g 9.81, d 2 mm:
// h_f 6 mm gives Re 0.830, theta 0.538; h_f 7 mm gives Re 0.968, theta 0.462 (the paper
// states 0.97 and 0.45 "for 6 mm": its numbers match about 7 mm of liquid).
//
// Mean heights (mean_heights): per size class, the mean centre height of the grains of the
// class (count weighted), collective.
//
// Tracked grains (TrackedGrains). The paper marks coarse grains "from the surface to half of the
// bed" numbered 1 (nearest the surface) to 5. select(): target points on the vertical line
// through the centre of the plane, at heights z_k = z_s - (k - 1/2) (z_s - z_half) / N,
// k = 1..N (z_s the surface, z_half the middle of the bed); for each target in turn the grain of
// the class nearest to it (Euclidean distance, ties by lowest id) not yet chosen; the chosen are
// then numbered by height, highest first; the choice is collective and the same on every rank,
// and the owners flag their grains dem::kTracked (the
// flag migrates with the body). record(): the tracked grains' state, one row per grain, gathered
// on rank 0 by one sum of N slots (no per-particle MPI); x is unwrapped across the periodic side
// (a jump of more than half the period between records is taken as a crossing), so x(t) is the
// distance travelled.
//
// Covered by tests/unit/bed_statistics_test.cpp (slice volumes against the exact sphere, the
// profile integral to round-off, surface of a synthetic profile, hand values of Re and theta,
// mean heights, selection order and unwrapping).
#pragma once
#include <petscsys.h>

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "talus/core/petsc_compat.hpp"
#include "talus/dem/particles.hpp"

namespace talus::diagnostics {

using dem::Vec3;

// The owned grains of a rank, one entry per body.
struct GrainView {
  std::span<const std::int64_t> id;
  std::span<const std::int32_t> size_class;
  std::span<const PetscReal> diameter;
  std::span<const Vec3> position;
  std::span<const Vec3> velocity;
  std::size_t size() const { return id.size(); }
};
GrainView owned_grains(const dem::ParticleStore &store);

// Exact volume of the part of a sphere (centre height zc, radius r) between heights z0 < z1.
PetscReal sphere_slice_volume(PetscReal zc, PetscReal r, PetscReal z0, PetscReal z1);

class BedProfiles {
 public:
  // `area` is the plane area A of the bed (m^2), `classes` the number of size classes.
  PetscErrorCode setup(MPI_Comm comm, PetscReal z_lo, PetscReal z_hi, PetscInt bins,
                       PetscReal area, PetscInt classes);
  // Adds one sample of this rank's owned grains (no communication).
  void add_sample(const GrainView &grains);
  // Collective: the time averages over the samples so far (the same on every rank).
  struct Result {
    std::vector<PetscReal> z;                          // bin centres (m)
    std::vector<PetscReal> phi;                        // packing fraction, all grains
    std::vector<std::vector<PetscReal>> phi_class;     // per size class
    std::vector<PetscReal> velocity;                   // mean stream-wise solid velocity (m/s)
    PetscInt samples = 0;
  };
  PetscErrorCode result(Result *r) const;
  // Forgets the samples (the averaging window starts again).
  void reset();

  PetscInt bins() const { return static_cast<PetscInt>(volume_.size()); }
  PetscReal bin_height() const { return dz_; }
  PetscReal area() const { return area_; }
  PetscInt samples() const { return samples_; }

  // Checkpoints: this rank's sums (sum_words() words) and, collectively, their sums over all
  // ranks; restore_sums puts sums back (a rank's own on the same rank count; on another, the
  // global sums on rank 0 and zeros elsewhere) with the sample count.
  std::size_t sum_words() const { return volume_.size() + momentum_.size() + class_volume_.size(); }
  std::vector<PetscReal> rank_sums() const;
  PetscErrorCode global_sums(std::vector<PetscReal> *sums) const;
  PetscErrorCode restore_sums(std::span<const PetscReal> sums, PetscInt samples);

 private:
  MPI_Comm comm_ = MPI_COMM_NULL;
  PetscReal z_lo_ = 0.0, dz_ = 1.0, area_ = 1.0;
  PetscInt classes_ = 1, samples_ = 0;
  // Sums over samples of this rank's grains: volume, volume per class (bin-major), volume x u_x.
  std::vector<PetscReal> volume_, class_volume_, momentum_;
};

// Bed surface height from a packing-fraction profile (bin centres z, values phi, bin height dz),
// defined above; an error if the profile has no grains.
PetscErrorCode bed_surface_height(std::span<const PetscReal> z, std::span<const PetscReal> phi,
                                  PetscReal dz, PetscReal *surface, PetscReal *bulk_phi);

struct CouetteNumbers {
  PetscReal shear_stress = 0.0;  // tau_b (Pa)
  PetscReal reynolds = 0.0;      // u_lid h_f / nu
  PetscReal shields = 0.0;       // tau_b / ((rho_p - rho_f) g d)
};
CouetteNumbers couette_numbers(PetscReal lid_speed, PetscReal liquid_height, PetscReal nu,
                               PetscReal rho_f, PetscReal rho_p, PetscReal g, PetscReal d);

// Collective: the mean centre height of each of `classes` size classes (NaN for an empty class)
// and the global count of each.
PetscErrorCode mean_heights(MPI_Comm comm, const GrainView &grains, PetscInt classes,
                            std::vector<PetscReal> *height, std::vector<PetscInt> *count);

class TrackedGrains {
 public:
  // Collective: chooses `count` grains of `size_class` nearest to the targets described above,
  // between the surface `z_surface` and `z_half`, on the vertical line (x_c, y_c); flags the
  // owned ones kTracked in `store`. Fewer grains of the class than `count` is an error.
  PetscErrorCode select(MPI_Comm comm, dem::ParticleStore *store, std::int32_t size_class,
                        PetscInt count, PetscReal x_c, PetscReal y_c, PetscReal z_surface,
                        PetscReal z_half, PetscReal period_x);
  // Collective: one row per tracked grain on rank 0 (grain number k = 1..N, id, x unwrapped,
  // y, z, u_x, u_z), appended to `rows`, each row `columns().size()` values starting with t.
  PetscErrorCode record(PetscReal t, const dem::ParticleStore &store,
                        std::vector<std::vector<PetscReal>> *rows);
  static const std::vector<std::string> &columns();
  const std::vector<std::int64_t> &ids() const { return ids_; }
  // Checkpoints: the ids and rank 0's unwrapping state of `count` grains in 1 + 3 count words
  // (zeros before select()); restore takes them back on every rank.
  std::vector<PetscReal> checkpoint_words(PetscInt count) const;
  PetscErrorCode restore(MPI_Comm comm, std::span<const PetscReal> words, PetscReal period_x);

 private:
  MPI_Comm comm_ = MPI_COMM_NULL;
  std::vector<std::int64_t> ids_;      // in grain order (1 nearest the surface)
  std::vector<PetscReal> last_x_, offset_x_;  // rank 0: unwrapping state per grain
  PetscReal period_x_ = 0.0;
  bool recorded_ = false;
  std::vector<PetscReal> slots_;
};

}  // namespace talus::diagnostics
