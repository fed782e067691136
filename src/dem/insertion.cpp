// Random insertion of non-overlapping bodies, the continuous feed and the frozen bed
// (equations, options and parallel layout in include/talus/dem/insertion.hpp).
// Tests: tests/unit/insertion_test.cpp.
#include "talus/dem/insertion.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <numeric>

#include "talus/core/log.hpp"
#include "talus/core/options.hpp"
#include "talus/dem/shape_file.hpp"

namespace talus::dem {

namespace {

// Spheres (centre, radius) binned on a uniform grid over a box: each sphere is listed in every
// cell its bounding cube touches, so a query only looks at the cells of its own cube and the
// cost per query stays bounded at any size ratio.
class OverlapGrid {
 public:
  OverlapGrid(const Box &box, PetscReal cell) : box_(box) {
    Vec3 extent = box.hi - box.lo;
    // Cap the cell count (a huge box with tiny bodies) by coarsening the cells.
    const double cap = 4.0e6;
    while ((extent / cell).array().ceil().prod() > cap) cell *= 1.5;
    inv_h_ = 1.0 / cell;
    for (int a = 0; a < 3; ++a) n_[a] = std::max(1, static_cast<int>(std::ceil(extent[a] * inv_h_)));
    cells_.resize(static_cast<std::size_t>(n_[0]) * n_[1] * n_[2]);
  }
  bool overlaps(const Vec3 &x, PetscReal r) const {
    bool hit = false;
    for_cells(x, r, [&](const std::vector<std::int32_t> &cell) {
      for (std::int32_t k : cell) {
        const PetscReal reach = r + r_[k];
        if ((x - x_[k]).squaredNorm() < reach * reach) {
          hit = true;
          return;
        }
      }
    });
    return hit;
  }
  void add(const Vec3 &x, PetscReal r) {
    const auto k = static_cast<std::int32_t>(x_.size());
    x_.push_back(x);
    r_.push_back(r);
    for_cells(x, r, [&](std::vector<std::int32_t> &cell) { cell.push_back(k); });
  }

 private:
  template <class F>
  void for_cells(const Vec3 &x, PetscReal r, F &&f) const {
    int lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::clamp(static_cast<int>(std::floor((x[a] - r - box_.lo[a]) * inv_h_)), 0, n_[a] - 1);
      hi[a] = std::clamp(static_cast<int>(std::floor((x[a] + r - box_.lo[a]) * inv_h_)), 0, n_[a] - 1);
    }
    for (int i = lo[0]; i <= hi[0]; ++i)
      for (int j = lo[1]; j <= hi[1]; ++j)
        for (int k = lo[2]; k <= hi[2]; ++k)
          f(const_cast<std::vector<std::int32_t> &>(
              cells_[(static_cast<std::size_t>(i) * n_[1] + j) * n_[2] + k]));
  }
  Box box_;
  PetscReal inv_h_ = 1.0;
  int n_[3] = {1, 1, 1};
  std::vector<std::vector<std::int32_t>> cells_;
  std::vector<Vec3> x_;
  std::vector<PetscReal> r_;
};

std::vector<std::string> split_list(const std::string &s) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= s.size()) {
    std::size_t end = s.find(',', start);
    if (end == std::string::npos) end = s.size();
    std::string item = s.substr(start, end - start);
    item.erase(0, item.find_first_not_of(" \t"));
    item.erase(item.find_last_not_of(" \t") + 1);
    out.push_back(item);
    start = end + 1;
  }
  return out;
}

PetscErrorCode check_fractions(MPI_Comm comm, const char *name, const std::vector<PetscReal> &f,
                               std::size_t expected, const char *of) {
  PetscFunctionBeginUser;
  PetscCheck(f.size() == expected, comm, PETSC_ERR_USER_INPUT,
             "Option %s has %zu entries but there are %zu %s; give one fraction for each.", name,
             f.size(), expected, of);
  const PetscReal sum = std::accumulate(f.begin(), f.end(), 0.0);
  PetscCheck(std::abs(sum - 1.0) <= 1e-6, comm, PETSC_ERR_USER_INPUT,
             "The fractions of option %s add up to %.9g, not 1; correct them (Talus does not "
             "rescale them).",
             name, (double)sum);
  PetscFunctionReturn(PETSC_SUCCESS);
}

}  // namespace

PetscErrorCode read_box(PetscOptionItems *PetscOptionsObject, const char *name, const char *help,
                        Box *box, PetscBool *set) {
  const PetscReal def[6] = {box->lo.x(), box->lo.y(), box->lo.z(),
                            box->hi.x(), box->hi.y(), box->hi.z()};
  PetscReal v[6];
  PetscBool given = PETSC_FALSE;
  PetscFunctionBeginUser;
  PetscCall(opt::real_list(PetscOptionsObject, name, help, def, v, opt::Any, &given));
  if (given) {
    for (int a = 0; a < 3; ++a)
      PetscCheck(v[a + 3] > v[a], PetscOptionsObject->comm, PETSC_ERR_USER_INPUT,
                 "Option %s = %g,%g,%g,%g,%g,%g is not a box: it must be x0,y0,z0,x1,y1,z1 with "
                 "x1 > x0, y1 > y0 and z1 > z0.",
                 name, v[0], v[1], v[2], v[3], v[4], v[5]);
    box->lo = Vec3(v[0], v[1], v[2]);
    box->hi = Vec3(v[3], v[4], v[5]);
  }
  if (set) *set = given;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode SizeDistribution::set(MPI_Comm comm, std::vector<PetscReal> d,
                                     std::vector<PetscReal> f) {
  PetscFunctionBeginUser;
  PetscCheck(!d.empty(), comm, PETSC_ERR_USER_INPUT,
             "Option -dem_size_diameters needs at least one size class.");
  PetscCall(check_fractions(comm, "-dem_size_mass_fractions", f, d.size(),
                            "size classes in -dem_size_diameters"));
  diameters = std::move(d);
  mass_fractions = std::move(f);
  number_fractions.resize(diameters.size());
  PetscReal total = 0;
  for (std::size_t i = 0; i < diameters.size(); ++i)
    total += number_fractions[i] = mass_fractions[i] / std::pow(diameters[i], 3);
  for (auto &n : number_fractions) n /= total;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Insertion::setup(MPI_Comm comm, ParticleStore *store, std::int32_t material,
                                PetscReal density) {
  std::vector<PetscReal> diameters, fractions;
  std::string shapes = "sphere";
  std::vector<std::string> shape_names;
  PetscReal velocity[3] = {0, 0, 0}, feed_velocity[3] = {0, 0, 0};
  const PetscReal zero3[3] = {0, 0, 0};
  PetscInt seed = 32452867;
  PetscBool freeze_set = PETSC_FALSE;
  PetscFunctionBeginUser;
  comm_ = comm;
  material_ = material;
  density_ = density;
  PetscCall(read_mass_property_options(comm, &mass_options_));
  PetscOptionsBegin(comm, "", "DEM insertion, feed and frozen bed", "");
  PetscCall(opt::real_vector(PetscOptionsObject, "-dem_size_diameters",
                             "Volume-equivalent diameters of the size classes (m)", {0.01},
                             &diameters, opt::Positive));
  PetscCall(opt::real_vector(PetscOptionsObject, "-dem_size_mass_fractions",
                             "Mass fractions of the size classes (the grading curve; sum 1)",
                             std::vector<PetscReal>(diameters.size(), 1.0 / diameters.size()),
                             &fractions, opt::UnitInterval));
  PetscCall(opt::string(PetscOptionsObject, "-dem_shapes",
                        "Body shapes: 'sphere' or shape files (cases/shapes/*.shape), "
                        "comma-separated",
                        shapes, &shapes));
  shape_names = split_list(shapes);
  PetscCall(opt::real_vector(PetscOptionsObject, "-dem_shape_number_fractions",
                             "Number fractions of the shapes in -dem_shapes (sum 1)",
                             std::vector<PetscReal>(shape_names.size(), 1.0 / shape_names.size()),
                             &shape_fractions_, opt::UnitInterval));
  PetscCall(read_box(PetscOptionsObject, "-dem_insert_box",
                     "Batch insertion box x0,y0,z0,x1,y1,z1 (m)", &batch_box_));
  PetscCall(opt::integer(PetscOptionsObject, "-dem_insert_count", "Bodies per insertion batch",
                         batch_count_, &batch_count_, 0));
  PetscCall(opt::integer(PetscOptionsObject, "-dem_insert_batches", "Number of insertion batches",
                         batches_, &batches_, 1));
  PetscCall(opt::real(PetscOptionsObject, "-dem_insert_start", "Time of the first batch (s)",
                      batch_start_, &batch_start_, opt::NonNegative));
  PetscCall(opt::real(PetscOptionsObject, "-dem_insert_interval", "Time between batches (s)",
                      batch_interval_, &batch_interval_, opt::NonNegative));
  PetscCall(opt::real_list(PetscOptionsObject, "-dem_insert_velocity",
                           "Initial velocity of batch bodies (m/s)", zero3, velocity));
  PetscCall(opt::integer(PetscOptionsObject, "-dem_insert_max_attempts",
                         "Random positions a batch may draw per body (on average over the batch)", max_attempts_,
                         &max_attempts_, 1));
  PetscCall(opt::boolean(PetscOptionsObject, "-dem_insert_allow_partial",
                         "A batch that cannot place all its bodies warns instead of stopping",
                         allow_partial_, &allow_partial_));
  PetscCall(opt::integer(PetscOptionsObject, "-dem_insert_seed",
                         "Seed of the insertion random numbers", seed, &seed, 0));
  PetscCall(opt::real(PetscOptionsObject, "-dem_feed_rate",
                      "Continuous feed through -dem_feed_box (bodies per second; 0 = none)",
                      feed_rate_, &feed_rate_, opt::NonNegative));
  PetscCall(read_box(PetscOptionsObject, "-dem_feed_box", "Feed inlet box x0,y0,z0,x1,y1,z1 (m)",
                     &feed_box_));
  PetscCall(opt::real_list(PetscOptionsObject, "-dem_feed_velocity",
                           "Initial velocity of fed bodies (m/s)", zero3, feed_velocity));
  PetscCall(opt::real(PetscOptionsObject, "-dem_freeze_below",
                      "Freeze bodies whose centre is below this height (m) at -dem_freeze_time "
                      "(a fixed rough bed); absent = none",
                      0.0, &freeze_height_, opt::Any, &freeze_set));
  PetscCall(opt::real(PetscOptionsObject, "-dem_freeze_time", "When to freeze the bed (s)",
                      freeze_time_, &freeze_time_, opt::NonNegative));
  PetscOptionsEnd();

  PetscCall(sizes_.set(comm, diameters, fractions));
  PetscCall(check_fractions(comm, "-dem_shape_number_fractions", shape_fractions_,
                            shape_names.size(), "shapes in -dem_shapes"));
  PetscCheck(batch_count_ == 0 || !batch_box_.empty(), comm, PETSC_ERR_USER_INPUT,
             "Option -dem_insert_count %" PetscInt_FMT " needs an insertion box: give "
             "-dem_insert_box x0,y0,z0,x1,y1,z1.",
             batch_count_);
  PetscCheck(feed_rate_ == 0 || !feed_box_.empty(), comm, PETSC_ERR_USER_INPUT,
             "Option -dem_feed_rate %g needs an inlet box: give -dem_feed_box x0,y0,z0,x1,y1,z1.",
             (double)feed_rate_);
  if (!freeze_set) freeze_height_ = PETSC_MIN_REAL;
  batch_velocity_ = Vec3(velocity[0], velocity[1], velocity[2]);
  feed_velocity_ = Vec3(feed_velocity[0], feed_velocity[1], feed_velocity[2]);
  random_.seed(static_cast<std::uint64_t>(seed));
  class_counts_.assign(sizes_.size(), 0);

  // Shapes: the built-in sphere or a template integrated from its file, once per shape.
  for (const std::string &name : shape_names) {
    PetscCheck(!name.empty(), comm, PETSC_ERR_USER_INPUT,
               "Option -dem_shapes = '%s' has an empty entry; list 'sphere' or shape files "
               "separated by commas.",
               shapes.c_str());
    if (name == "sphere") {
      shape_templates_.push_back(0);
      continue;
    }
    char path[PETSC_MAX_PATH_LEN];
    PetscCall(PetscStrreplace(comm, name.c_str(), path, sizeof path));
    ShapeFile file;
    PetscCall(read_shape_file(comm, path, &file));
    PetscCallCXX(shape_templates_.push_back(
        store->add_template(make_body_template(file, mass_options_))));
  }
  min_sphere_radius_ = PETSC_MAX_REAL;
  for (std::int32_t t : shape_templates_) {
    const BodyTemplate &shape = store->body_template(t);
    const PetscReal rb = shape.unit_bounding_radius();
    shape_bounding_radius_.push_back(rb);
    const auto [r_lo, r_hi] = std::minmax_element(shape.sphere_radii.begin(), shape.sphere_radii.end());
    for (PetscReal d : sizes_.diameters) {
      max_bounding_radius_ = std::max(max_bounding_radius_, d * rb);
      min_sphere_radius_ = std::min(min_sphere_radius_, d * *r_lo);
      max_sphere_radius_ = std::max(max_sphere_radius_, d * *r_hi);
    }
  }
  PetscMPIInt rank;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  if (!owns_) owns_ = [rank](const Vec3 &) { return rank == 0; };
  PetscFunctionReturn(PETSC_SUCCESS);
}

std::vector<std::int32_t> Insertion::plan_classes(PetscInt count) const {
  std::vector<PetscInt> counts = class_counts_;
  PetscInt total = std::accumulate(counts.begin(), counts.end(), PetscInt{0});
  std::vector<std::int32_t> plan;
  plan.reserve(count);
  for (PetscInt n = 0; n < count; ++n, ++total) {
    std::int32_t best = 0;
    PetscReal best_deficit = PETSC_MIN_REAL;
    for (std::size_t i = 0; i < sizes_.size(); ++i) {
      const PetscReal deficit = sizes_.number_fractions[i] * (total + 1) - counts[i];
      if (deficit > best_deficit) best_deficit = deficit, best = static_cast<std::int32_t>(i);
    }
    ++counts[best];
    plan.push_back(best);
  }
  // Largest first: a large body needs a hole free of small ones, which random small bodies
  // placed before it would almost never leave (at 10:1 the chance is ~e^-12 at 9 % solids).
  std::stable_sort(plan.begin(), plan.end(), [&](std::int32_t a, std::int32_t b) {
    return sizes_.diameters[a] > sizes_.diameters[b];
  });
  return plan;
}

std::int32_t Insertion::shape_of(double u) const {
  for (std::size_t s = 0; s + 1 < shape_fractions_.size(); ++s) {
    if (u < shape_fractions_[s]) return static_cast<std::int32_t>(s);
    u -= shape_fractions_[s];
  }
  return static_cast<std::int32_t>(shape_fractions_.size() - 1);
}

PetscErrorCode Insertion::insert(ParticleStore *store, const Box &region, PetscInt count,
                                 const Vec3 &velocity, PetscInt *placed) {
  static PetscLogEvent event = -1;
  PetscFunctionBeginUser;
  if (event < 0) PetscCall(log::event("DEMInsert", &event));
  PetscCall(PetscLogEventBegin(event, 0, 0, 0, 0));
  *placed = 0;
  // Body k of the batch tries attempts a = 0, 1, ... (numbers of CounterStream(key, k, a)) and
  // takes the first one that overlaps neither an existing sphere nor bodies 0..k-1 of the
  // batch; the batch may draw max_attempts per body in all (like LIGGGHTS insert/pack), so the
  // last bodies of a dense batch can use the draws the first ones did not need. That result
  // does not depend on the ranks. The existing spheres are spread over the ranks, so the
  // evaluation goes in rounds: every rank tests windows of attempts of the next bodies against
  // its own spheres (`existing`), one reduction ORs the verdicts, and every rank then accepts
  // the same bodies in order against the batch's own (`batch`, the same on every rank).
  Box reach = region;
  reach.lo.array() -= 2 * max_bounding_radius_;
  reach.hi.array() += 2 * max_bounding_radius_;
  const PetscReal cell = 4.0 * std::max(min_sphere_radius_, max_sphere_radius_ / 8.0);
  const auto &spheres = store->spheres();
  OverlapGrid existing(reach, cell), batch(reach, cell);
  // The shifts by whole periods that may bring a sphere near the region (only 0 when nothing
  // is periodic).
  std::vector<Vec3> shifts;
  for (int i = -1; i <= 1; ++i)
    for (int j = -1; j <= 1; ++j)
      for (int k = -1; k <= 1; ++k) {
        const int n[3] = {i, j, k};
        bool allowed = true;
        for (int a = 0; a < 3; ++a) allowed = allowed && (n[a] == 0 || periodic_[a]);
        if (allowed && (i || j || k)) shifts.push_back(Vec3(i * period_[0], j * period_[1], k * period_[2]));
      }
  // A sphere's periodic images that reach the region.
  auto add_images = [&](OverlapGrid &grid, const Vec3 &x, PetscReal r) {
    bool added = false;
    for (const Vec3 &shift : shifts)
      if (reach.contains(x + shift)) grid.add(x + shift, r), added = true;
    return added;
  };
  int any_existing = 0;
  for (PetscInt i = 0; i < store->owned_spheres(); ++i) {
    if (add_images(existing, spheres.position[i], spheres.radius[i])) any_existing = 1;
    if (!reach.contains(spheres.position[i])) continue;
    existing.add(spheres.position[i], spheres.radius[i]);
    any_existing = 1;
  }
  // Without existing spheres near the region on any rank no verdict is needed: no rounds.
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &any_existing, 1, MPI_INT, MPI_MAX, comm_));

  const std::uint64_t key = random_.bits();
  const PetscInt budget = max_attempts_ * count;
  const std::vector<std::int32_t> plan = plan_classes(count);
  struct Pending {
    std::int32_t shape;
    PetscReal d;
    Box inner;
    std::vector<unsigned char> blocked;  // by an existing sphere, per attempt tested so far
  };
  auto candidate = [&](PetscInt k, const Pending &p, PetscInt a, Vec3 *x, Quat *q) {
    CounterStream numbers(key, static_cast<std::uint64_t>(k), static_cast<std::uint64_t>(a));
    for (int d = 0; d < 3; ++d) (*x)[d] = numbers.uniform(p.inner.lo[d], p.inner.hi[d]);  // x, y, z in order
    *q = numbers.orientation();
  };
  auto fits = [&](const OverlapGrid &grid, const Pending &p, const Vec3 &x, const Quat &q) {
    const BodyTemplate &t = store->body_template(shape_templates_[p.shape]);
    const Eigen::Matrix3d rotation = q.toRotationMatrix();
    for (std::size_t s = 0; s < t.sphere_count(); ++s)
      if (grid.overlaps(x + p.d * (rotation * t.sphere_offsets[s]), p.d * t.sphere_radii[s])) return false;
    return true;
  };
  std::deque<Pending> pending;  // bodies head, head + 1, ...
  auto add_pending = [&](PetscInt k) -> PetscErrorCode {
    PetscFunctionBeginUser;
    CounterStream numbers(key, static_cast<std::uint64_t>(k), ~std::uint64_t{0});
    Pending p;
    p.shape = shape_templates_.size() == 1 ? 0 : shape_of(numbers.uniform());
    p.d = sizes_.diameters[plan[k]];
    const PetscReal rb = p.d * shape_bounding_radius_[p.shape];
    p.inner = region;
    p.inner.lo.array() += rb;
    p.inner.hi.array() -= rb;
    PetscCheck(!p.inner.empty(), comm_, PETSC_ERR_USER_INPUT,
               "A body of diameter %g m (bounding radius %g m) does not fit in the insertion box "
               "[%g,%g]x[%g,%g]x[%g,%g]; enlarge the box.",
               (double)p.d, (double)rb, region.lo.x(), region.hi.x(), region.lo.y(), region.hi.y(),
               region.lo.z(), region.hi.z());
    pending.push_back(std::move(p));
    PetscFunctionReturn(PETSC_SUCCESS);
  };
  constexpr PetscInt lookahead = 1024;  // bodies with attempts in flight
  PetscReal attempts_per_body = 1.0;    // running mean, sizes the windows
  PetscInt head = 0, used = 0;          // next body to accept, draws used by accepted bodies
  std::vector<unsigned char> verdicts;
  std::vector<std::pair<PetscInt, PetscInt>> windows;  // (first attempt, attempts) per pending body
  bool exhausted = false;
  while (head < count && !exhausted) {
    while (static_cast<PetscInt>(pending.size()) < std::min(lookahead, count - head))
      PetscCall(add_pending(head + static_cast<PetscInt>(pending.size())));
    if (any_existing) {
      // Windows: the head body, whose tested attempts all failed, doubles them; new bodies get
      // eight times the mean attempts a body needs, so that few of them stall a round.
      const PetscInt fresh = std::max<PetscInt>(2, static_cast<PetscInt>(std::ceil(8.0 * attempts_per_body)));
      windows.assign(pending.size(), {0, 0});
      std::size_t total = 0;
      for (std::size_t i = 0; i < pending.size(); ++i) {
        const PetscInt tested = static_cast<PetscInt>(pending[i].blocked.size());
        PetscInt want = 0;
        if (i == 0 && tested > 0) want = std::min(std::max(tested, fresh), budget - used - tested);
        else if (tested == 0) want = std::min(fresh, budget - used);
        windows[i] = {tested, std::max<PetscInt>(want, 0)};
        total += windows[i].second;
      }
      if (windows[0].second == 0) break;  // the head body has no draws left in the budget
      verdicts.assign(total, 0);
      std::size_t slot = 0;
      for (std::size_t i = 0; i < pending.size(); ++i)
        for (PetscInt a = windows[i].first; a < windows[i].first + windows[i].second; ++a, ++slot) {
          Vec3 x;
          Quat q;
          candidate(head + static_cast<PetscInt>(i), pending[i], a, &x, &q);
          verdicts[slot] = !fits(existing, pending[i], x, q);
        }
      PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, verdicts.data(), static_cast<PetscMPIInt>(total),
                                 MPI_UNSIGNED_CHAR, MPI_MAX, comm_));
      slot = 0;
      for (std::size_t i = 0; i < pending.size(); ++i) {
        auto &b = pending[i].blocked;
        b.insert(b.end(), verdicts.begin() + slot, verdicts.begin() + slot + windows[i].second);
        slot += windows[i].second;
      }
    }
    // Accept in order; a body whose tested attempts all fail ends the round (without
    // existing spheres every attempt is known free of them, up to the budget).
    while (!pending.empty()) {
      Pending &p = pending.front();
      const PetscInt known = any_existing ? static_cast<PetscInt>(p.blocked.size()) : budget - used;
      PetscInt found = -1;
      Vec3 x;
      Quat q;
      for (PetscInt a = 0; a < known && found < 0; ++a) {
        if (any_existing && p.blocked[a]) continue;
        candidate(head, p, a, &x, &q);
        if (fits(batch, p, x, q)) found = a;
        else if (any_existing) p.blocked[a] = 1;  // overlaps a body of this batch: stays blocked
      }
      if (found < 0 && !any_existing) exhausted = true;
      if (found >= 0 && used + found + 1 > budget) exhausted = true;
      if (found < 0 || exhausted) break;
      used += found + 1;
      attempts_per_body += 0.05 * (found + 1 - attempts_per_body);
      const BodyTemplate &t = store->body_template(shape_templates_[p.shape]);
      const Eigen::Matrix3d rotation = q.toRotationMatrix();
      for (std::size_t s = 0; s < t.sphere_count(); ++s) {
        const Vec3 centre = x + p.d * (rotation * t.sphere_offsets[s]);
        batch.add(centre, p.d * t.sphere_radii[s]);
        add_images(batch, centre, p.d * t.sphere_radii[s]);
      }
      const std::int32_t cls = plan[head];
      NewBody nb;
      nb.id = next_id_++;
      nb.template_index = shape_templates_[p.shape];
      nb.size_class = cls;
      nb.material = material_;
      nb.diameter = p.d;
      nb.density = density_;
      nb.position = x;
      nb.velocity = velocity;
      nb.orientation = q;
      if (owns_(x)) PetscCall(store->add_body(nb));
      ++class_counts_[cls];
      ++inserted_;
      ++*placed;
      ++head;
      pending.pop_front();
    }
  }
  PetscCall(PetscLogEventEnd(event, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Insertion::step(ParticleStore *store, PetscReal t, PetscReal dt) {
  PetscFunctionBeginUser;
  const PetscReal end = t + dt * (1.0 - 1e-9);
  while (batch_count_ > 0 && batches_done_ < batches_ &&
         batch_start_ + batches_done_ * batch_interval_ < end) {
    PetscInt placed;
    PetscCall(insert(store, batch_box_, batch_count_, batch_velocity_, &placed));
    ++batches_done_;
    if (placed < batch_count_) {
      PetscCheck(allow_partial_, comm_, PETSC_ERR_USER_INPUT,
                 "Insertion batch %" PetscInt_FMT " placed only %" PetscInt_FMT " of %" PetscInt_FMT
                 " bodies in -dem_insert_box after %" PetscInt_FMT " draws per body (the box is "
                 "too full); enlarge the box, lower -dem_insert_count, raise "
                 "-dem_insert_max_attempts, or accept it with -dem_insert_allow_partial.",
                 batches_done_, placed, batch_count_, max_attempts_);
      PetscCall(PetscPrintf(comm_,
                            "Warning: insertion batch %" PetscInt_FMT " placed %" PetscInt_FMT
                            " of %" PetscInt_FMT " bodies (the box is full).\n",
                            batches_done_, placed, batch_count_));
    }
  }
  if (feed_rate_ > 0) {
    feed_owed_ += feed_rate_ * dt;
    const auto due = static_cast<PetscInt>(std::floor(feed_owed_));
    if (due > 0) {
      PetscInt placed;
      PetscCall(insert(store, feed_box_, due, feed_velocity_, &placed));
      feed_owed_ -= placed;  // what did not fit stays owed, reported by feed_pending()
    }
  }
  if (!frozen_done_ && freeze_height_ > PETSC_MIN_REAL && freeze_time_ < end) {
    PetscInt frozen;
    PetscCall(freeze_below(store, freeze_height_, &frozen));
    PetscCall(PetscPrintf(comm_, "Froze %" PetscInt_FMT " bodies below z = %g m at t = %g s.\n",
                          frozen, (double)freeze_height_, (double)t));
    frozen_done_ = true;
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

bool Insertion::due(PetscReal t, PetscReal dt) const {
  const PetscReal end = t + dt * (1.0 - 1e-9);
  const bool batch = batch_count_ > 0 && batches_done_ < batches_ &&
                     batch_start_ + batches_done_ * batch_interval_ < end;
  const bool feed = feed_rate_ > 0 && feed_owed_ + feed_rate_ * dt >= 1.0;
  const bool freeze = !frozen_done_ && freeze_height_ > PETSC_MIN_REAL && freeze_time_ < end;
  return batch || feed || freeze;
}

std::vector<PetscReal> Insertion::counters() const {
  std::vector<PetscReal> c = {static_cast<PetscReal>(next_id_), static_cast<PetscReal>(inserted_),
                              static_cast<PetscReal>(batches_done_), feed_owed_,
                              frozen_done_ ? 1.0 : 0.0};
  for (PetscInt n : class_counts_) c.push_back(static_cast<PetscReal>(n));
  return c;
}

PetscErrorCode Insertion::restore(const std::string &random_state,
                                  std::span<const PetscReal> c) {
  PetscFunctionBeginUser;
  PetscCheck(c.size() == 5 + class_counts_.size(), comm_, PETSC_ERR_FILE_UNEXPECTED,
             "The checkpoint holds insertion counters for %zu size classes but this run has %zu "
             "(-dem_size_diameters); restart with the options of the checkpointed run.",
             c.size() < 5 ? (std::size_t)0 : c.size() - 5, class_counts_.size());
  PetscCall(random_.set_state(random_state));
  next_id_ = static_cast<std::int64_t>(c[0]);
  inserted_ = static_cast<PetscInt>(c[1]);
  batches_done_ = static_cast<PetscInt>(c[2]);
  feed_owed_ = c[3];
  frozen_done_ = c[4] != 0.0;
  for (std::size_t i = 0; i < class_counts_.size(); ++i)
    class_counts_[i] = static_cast<PetscInt>(c[5 + i]);
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Insertion::freeze_below(ParticleStore *store, PetscReal z, PetscInt *frozen) {
  auto &b = store->bodies();
  PetscInt local = 0;
  PetscFunctionBeginUser;
  for (PetscInt i = 0; i < store->owned_bodies(); ++i) {
    if (b.position[i].z() >= z) continue;
    b.flags[i] |= kFrozen;
    b.velocity[i].setZero();
    b.angular_velocity[i].setZero();
    b.angular_momentum[i].setZero();
    ++local;
  }
  // The neighbour list keeps each pair's effective mass, which freezing changes.
  if (local > 0) store->mark_layout_changed();
  PetscCallMPI(MPI_Allreduce(&local, frozen, 1, MPIU_INT, MPI_SUM, comm_));
  PetscFunctionReturn(PETSC_SUCCESS);
}

}  // namespace talus::dem
