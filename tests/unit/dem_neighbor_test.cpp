// Neighbour list: at a 10:1 size ratio the multi-level hashed cells find exactly the pairs a
// brute-force all-pairs search finds (within r_i + r_j + skin), the candidate count stays
// proportional to N (no quadratic blow-up), staleness follows half the skin, and contact
// history survives a rebuild after another body is removed (it is keyed by body id).
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>

#include "talus/dem/history_attachment.hpp"
#include "talus/dem/neighbor_list.hpp"

using namespace talus::dem;

namespace {
void fill_polydisperse(ParticleStore *store, int n, double box, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, box), size(std::log(0.1), std::log(1.0));
  for (int i = 0; i < n; ++i) {
    NewBody nb;
    nb.id = i;
    nb.diameter = 2 * std::exp(size(rng));
    nb.density = 1000;
    nb.position = Vec3(u(rng), u(rng), u(rng));
    ASSERT_EQ(store->add_body(nb), 0);
  }
}

// The pairs of the list (each once, as (lower, higher) index) and, by brute force over all
// pairs, those within r_i + r_j + skin: the two sets a correct list makes equal.
struct PairSets {
  std::set<std::pair<PetscInt, PetscInt>> found, expected;
};
PairSets list_and_brute_force_pairs(const ParticleStore &store, const NeighborList &nl, double skin) {
  PairSets p;
  for (std::size_t k = 0; k < nl.first.size(); ++k)
    p.found.insert({std::min(nl.first[k], nl.second[k]), std::max(nl.first[k], nl.second[k])});
  EXPECT_EQ(p.found.size(), nl.first.size()) << "a pair listed twice";
  const auto &s = store.spheres();
  for (PetscInt i = 0; i < store.total_spheres(); ++i)
    for (PetscInt j = i + 1; j < store.total_spheres(); ++j)
      if ((s.position[i] - s.position[j]).norm() < s.radius[i] + s.radius[j] + skin)
        p.expected.insert({i, j});
  return p;
}
}  // namespace

TEST(DemNeighbor, MatchesBruteForceAtTenToOneSizeRatio) {
  ParticleStore store;
  fill_polydisperse(&store, 3000, 12.0, 7);
  std::vector<std::unique_ptr<Wall>> walls;
  walls.push_back(make_plane_wall("floor", 0, Vec3::Zero(), Vec3::UnitZ()));
  NeighborList nl;
  const double skin = 0.05;
  ASSERT_EQ(nl.build(store, walls, skin), 0);
  const PairSets pairs = list_and_brute_force_pairs(store, nl, skin);
  EXPECT_EQ(pairs.found, pairs.expected);
  const auto &s = store.spheres();
  std::size_t near_floor = 0;
  for (PetscInt i = 0; i < store.total_spheres(); ++i) near_floor += s.position[i].z() < s.radius[i] + skin;
  EXPECT_EQ(nl.wall_sphere.size(), near_floor);
}

// A dense grid over a box 10^4 times the sphere size would have 10^12 cells: the grid takes
// larger cells instead (at most ~2 per sphere) and must still find every pair, including
// those of a tight cluster far from the rest.
TEST(DemNeighbor, SparseSpheresInAHugeBoxMatchBruteForce) {
  ParticleStore store;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> far(-5000.0, 5000.0), near(0.0, 3.0);
  for (int i = 0; i < 400; ++i) {
    NewBody nb;
    nb.id = i;
    nb.diameter = 0.5 + 0.5 * near(rng) / 3.0;
    nb.density = 1000;
    nb.position = i < 100 ? Vec3(far(rng), far(rng), far(rng)) : Vec3(near(rng), near(rng), near(rng));
    ASSERT_EQ(store.add_body(nb), 0);
  }
  std::vector<std::unique_ptr<Wall>> walls;
  NeighborList nl;
  const double skin = 0.1;
  ASSERT_EQ(nl.build(store, walls, skin), 0);
  const PairSets pairs = list_and_brute_force_pairs(store, nl, skin);
  EXPECT_GT(pairs.expected.size(), 1000u);
  EXPECT_EQ(pairs.found, pairs.expected);
}

TEST(DemNeighbor, StaleAfterHalfSkinAndHistoryFollowsBodies) {
  ParticleStore store;
  for (int i = 0; i < 3; ++i) {
    NewBody nb;
    nb.id = 10 + i;
    nb.diameter = 1.0;
    nb.density = 1000;
    nb.position = Vec3(0.99 * i, 0, 0);  // 0-1 and 1-2 overlap
    ASSERT_EQ(store.add_body(nb), 0);
  }
  std::vector<std::unique_ptr<Wall>> walls;
  NeighborList nl;
  ASSERT_EQ(nl.build(store, walls, 0.1), 0);
  ASSERT_EQ(nl.first.size(), 2u);
  EXPECT_FALSE(nl.stale(store, walls));
  store.spheres().position[2].x() += 0.049;
  EXPECT_FALSE(nl.stale(store, walls));
  store.spheres().position[2].x() += 0.002;
  EXPECT_TRUE(nl.stale(store, walls));
  store.spheres().position[2].x() -= 0.051;
  // Mark the history of pair (11, 12), then remove body 10: indices shift, history must follow.
  for (std::size_t k = 0; k < nl.first.size(); ++k)
    if (std::min(nl.first[k], nl.second[k]) == 1) nl.pair_history.tangential[k] = Vec3(1, 2, 3);
  const PetscInt gone[] = {0};
  ASSERT_EQ(store.remove_bodies(gone), 0);
  EXPECT_TRUE(nl.stale(store, walls));
  ASSERT_EQ(nl.build(store, walls, 0.1), 0);
  ASSERT_EQ(nl.first.size(), 1u);
  EXPECT_EQ(nl.pair_history.tangential[0], Vec3(1, 2, 3));
}

// A store without spheres (a fluid-only coupled box) has skin 0; its list stays fresh until a
// body is added.
TEST(DemNeighbor, EmptyStoreIsFreshUntilABodyArrives) {
  ParticleStore store;
  std::vector<std::unique_ptr<Wall>> walls;
  NeighborList nl;
  ASSERT_EQ(nl.build(store, walls, 0.0), 0);
  EXPECT_FALSE(nl.stale(store, walls));
  NewBody nb;
  nb.id = 1;
  nb.diameter = 1.0;
  nb.density = 1000;
  ASSERT_EQ(store.add_body(nb), 0);
  EXPECT_TRUE(nl.stale(store, walls));
}

TEST(DemNeighbor, CandidatesGrowLinearly) {
  // Same number density, 8x the spheres: candidates per sphere must not grow.
  std::vector<double> per_sphere;
  for (int scale : {1, 2}) {
    ParticleStore store;
    fill_polydisperse(&store, 1000 * scale * scale * scale, 8.0 * scale, 3);
    std::vector<std::unique_ptr<Wall>> walls;
    NeighborList nl;
    ASSERT_EQ(nl.build(store, walls, 0.05), 0);
    per_sphere.push_back(double(nl.first.size()) / store.total_spheres());
  }
  EXPECT_NEAR(per_sphere[1] / per_sphere[0], 1.0, 0.15);
}

TEST(DemNeighbor, HistoryTravelsAsRecordsOfTheLowerIdBody) {
  ParticleStore store;
  for (int i = 0; i < 2; ++i) {
    NewBody nb;
    nb.id = 40 - i;  // ids 40 and 39
    nb.diameter = 1.0;
    nb.density = 1000;
    nb.position = Vec3(0.99 * i, 0, 0.49);
    ASSERT_EQ(store.add_body(nb), 0);
  }
  std::vector<std::unique_ptr<Wall>> walls;
  walls.push_back(make_plane_wall("floor", 0, Vec3::Zero(), Vec3::UnitZ()));
  NeighborList nl;
  ASSERT_EQ(nl.build(store, walls, 0.1), 0);
  ASSERT_EQ(nl.first.size(), 1u);
  ASSERT_EQ(nl.wall_sphere.size(), 2u);
  nl.pair_history.tangential[0] = Vec3(1, 2, 3);
  for (Vec3 &r : nl.wall_history.rolling) r = Vec3(0, 0, 7);
  talus::dem::ContactHistoryAttachment attachment(nl);
  std::vector<PetscInt> counts;
  std::vector<std::byte> bytes;
  const std::int64_t ids[] = {40, 39};
  ASSERT_EQ(attachment.pack(ids, &counts, &bytes), 0);
  EXPECT_EQ(counts, (std::vector<PetscInt>{1, 2}));  // the pair goes with body 39
  EXPECT_EQ(bytes.size(), 3 * attachment.entry_bytes());
  // Another rank (a fresh list) receives them: the next build attaches them to the contacts.
  NeighborList other;
  talus::dem::ContactHistoryAttachment receiver(other);
  ASSERT_EQ(receiver.unpack(bytes), 0);
  ASSERT_EQ(other.build(store, walls, 0.1), 0);
  EXPECT_EQ(other.pair_history.tangential[0], Vec3(1, 2, 3));
  for (const Vec3 &r : other.wall_history.rolling) EXPECT_EQ(r, Vec3(0, 0, 7));
  ASSERT_EQ(attachment.erase(ids), 0);
  counts.clear();
  bytes.clear();
  ASSERT_EQ(attachment.pack(ids, &counts, &bytes), 0);
  EXPECT_TRUE(bytes.empty());
}

TEST(DemNeighbor, OwnedGhostPairsOnlyOnTheLowerIdSide) {
  ParticleStore store;
  NewBody nb;
  nb.id = 5;
  nb.diameter = 1.0;
  nb.density = 1000;
  ASSERT_EQ(store.add_body(nb), 0);
  for (std::int64_t ghost_id : {3, 8}) {
    const PetscInt g = store.append_ghost_body();
    store.bodies().id[g] = ghost_id;
    store.bodies().mass[g] = 1;
    store.append_ghost_sphere(g, 0, Vec3(0.9, 0, 0), 0.5, 0);
  }
  std::vector<std::unique_ptr<Wall>> walls;
  NeighborList nl;
  ASSERT_EQ(nl.build(store, walls, 0.1), 0);
  ASSERT_EQ(nl.first.size(), 1u);  // 5 with 8 here; 3 with 5 on the rank owning 3
  const PetscInt ghost = nl.first[0] == 0 ? nl.second[0] : nl.first[0];
  EXPECT_EQ(store.bodies().id[store.spheres().body[ghost]], 8);
}
