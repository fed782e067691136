// The particle store: mass and inertia scaling of templates, sphere placement, removal that
// keeps order and every field, ghosts after owned entries.
#include <gtest/gtest.h>

#include <cmath>

#include "talus/dem/particles.hpp"

using talus::dem::BodyTemplate;
using talus::dem::NewBody;
using talus::dem::ParticleStore;
using talus::dem::Quat;
using talus::dem::Vec3;

namespace {
BodyTemplate dimer() {
  // Two touching spheres of radius 1/4 on the x axis: a test shape, not a real template
  // (its unit volume is not pi/6), enough to check placement and scaling.
  BodyTemplate t;
  t.name = "dimer";
  t.sphere_offsets = {Vec3(-0.25, 0, 0), Vec3(0.25, 0, 0)};
  t.sphere_radii = {0.25, 0.25};
  t.unit_volume = 2 * 4.0 / 3.0 * M_PI * std::pow(0.25, 3);
  t.unit_principal_moments = Vec3(1, 2, 3);
  return t;
}
}  // namespace

TEST(DemParticles, SphereMassAndInertiaScaleWithDiameter) {
  ParticleStore store;
  NewBody nb;
  nb.id = 7;
  nb.diameter = 0.005;
  nb.density = 4000;
  nb.angular_velocity = Vec3(0, 0, 10);
  ASSERT_EQ(store.add_body(nb), 0);
  const double r = 0.0025, m = 4000 * 4.0 / 3.0 * M_PI * r * r * r;
  EXPECT_NEAR(store.bodies().mass[0], m, 1e-14 * m);
  EXPECT_NEAR(store.bodies().principal_moments[0].x(), 0.4 * m * r * r, 1e-12 * m * r * r);
  EXPECT_NEAR(store.bodies().angular_momentum[0].z(), 0.4 * m * r * r * 10, 1e-10 * m * r * r);
  EXPECT_EQ(store.owned_spheres(), 1);
  EXPECT_DOUBLE_EQ(store.spheres().radius[0], r);
}

TEST(DemParticles, ClumpSpheresFollowOrientationAndRemovalKeepsOrder) {
  ParticleStore store;
  const auto tid = store.add_template(dimer());
  for (int i = 0; i < 3; ++i) {
    NewBody nb;
    nb.id = 100 + i;
    nb.template_index = tid;
    nb.diameter = 2.0;
    nb.density = 1.0;
    nb.position = Vec3(10.0 * i, 0, 0);
    nb.orientation = Quat(Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ()));
    ASSERT_EQ(store.add_body(nb), 0);
  }
  EXPECT_EQ(store.owned_spheres(), 6);
  // Rotated by 90 degrees about z: the body x axis points along world y.
  EXPECT_NEAR(store.spheres().position[1].y(), 0.5, 1e-14);
  EXPECT_NEAR(store.spheres().radius[1], 0.5, 1e-14);
  EXPECT_NEAR(store.bodies().principal_moments[0].z(), 3 * 32.0, 1e-12);
  const PetscInt gone[] = {1};
  ASSERT_EQ(store.remove_bodies(gone), 0);
  ASSERT_EQ(store.owned_bodies(), 2);
  EXPECT_EQ(store.bodies().id[1], 102);
  EXPECT_EQ(store.owned_spheres(), 4);
  EXPECT_EQ(store.spheres().body[3], 1);
  EXPECT_NEAR(store.spheres().position[3].x(), 20.0, 1e-12);
}

// Spatial re-ordering (DemSystem, -dem_sort_interval) permutes whole body rows: ids, state
// and the derived spheres move together.
TEST(DemParticles, ReorderMovesWholeBodiesAndTheirSpheres) {
  ParticleStore store;
  BodyTemplate pair;
  pair.name = "pair";
  pair.sphere_offsets = {Vec3(-0.25, 0, 0), Vec3(0.25, 0, 0)};
  pair.sphere_radii = {0.3, 0.3};
  pair.unit_volume = 0.2;
  pair.unit_principal_moments = Vec3(0.01, 0.02, 0.02);
  const std::int32_t t = store.add_template(pair);
  for (int i = 0; i < 4; ++i) {
    NewBody nb;
    nb.id = 100 + i;
    nb.template_index = i % 2 ? t : 0;
    nb.diameter = 1.0 + i;
    nb.density = 1000;
    nb.position = Vec3(10.0 * i, 0, 0);
    nb.velocity = Vec3(0, i, 0);
    ASSERT_EQ(store.add_body(nb), 0);
  }
  const std::vector<PetscInt> order = {2, 0, 3, 1};
  const std::uint64_t before = store.layout_version();
  ASSERT_EQ(store.reorder_bodies(order), 0);
  EXPECT_NE(store.layout_version(), before);
  const talus::dem::Bodies &b = store.bodies();
  const talus::dem::Spheres &s = store.spheres();
  ASSERT_EQ(store.owned_spheres(), 6);
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(b.id[k], 100 + order[k]);
    EXPECT_EQ(b.velocity[k].y(), order[k]);
    EXPECT_EQ(b.sphere_count[k], order[k] % 2 ? 2 : 1);
    for (PetscInt q = b.first_sphere[k]; q < b.first_sphere[k] + b.sphere_count[k]; ++q) {
      EXPECT_EQ(s.body[q], k);
      EXPECT_NEAR(s.position[q].x(), 10.0 * order[k], 0.5 * (1.0 + order[k]));
    }
  }
}

TEST(DemParticles, GhostsSitAfterOwnedEntries) {
  ParticleStore store;
  NewBody nb;
  nb.id = 1;
  nb.diameter = 1;
  nb.density = 1;
  ASSERT_EQ(store.add_body(nb), 0);
  const PetscInt g = store.append_ghost_body();
  store.append_ghost_sphere(g, 0, Vec3(1, 0, 0), 0.5, 0);
  EXPECT_EQ(store.total_bodies(), 2);
  EXPECT_EQ(store.owned_bodies(), 1);
  EXPECT_EQ(store.total_spheres(), 2);
  PetscPushErrorHandler(PetscReturnErrorHandler, nullptr);
  EXPECT_NE(store.add_body(nb), 0);  // ghosts present
  PetscPopErrorHandler();
  store.clear_ghosts();
  EXPECT_EQ(store.total_spheres(), 1);
}
