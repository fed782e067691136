// Walls the DEM spheres touch: infinite planes (one-sided half-spaces), finite rectangles
// (two-sided, with edges and corners), and cylinders (contact from inside or outside, finite or
// infinite, able to rotate about their axis). Every wall has a material and a prescribed
// translation velocity; a cylinder also a spin rate about its axis. Wall-sphere contacts use
// the same contact models as sphere-sphere contacts with the wall as an infinitely massive,
// infinitely large partner (R* = r, m* = m of the body).
//
// Options (read_walls): -dem_walls a,b,...  and for each name:
//   -dem_wall_<name>_type plane|rectangle|cylinder
//   -dem_wall_<name>_point x,y,z        plane: a point; rectangle: centre; cylinder: axis start
//   -dem_wall_<name>_normal x,y,z       plane: side the spheres are on
//   -dem_wall_<name>_edge_u / _edge_v   rectangle: half-edge vectors (normal = u x v)
//   -dem_wall_<name>_axis x,y,z         cylinder axis direction
//   -dem_wall_<name>_radius, _length    cylinder radius; length along the axis (0 = infinite)
//   -dem_wall_<name>_side inside|outside
//   -dem_wall_<name>_spin               cylinder angular velocity about its axis (rad/s)
//   -dem_wall_<name>_velocity x,y,z     prescribed translation velocity (m/s)
//   -dem_wall_<name>_material           a name of -dem_materials (default: the last one)
// Tests: tests/unit/dem_walls_test.cpp.
#pragma once
#include <petscsys.h>

#include <memory>
#include <string>
#include <vector>

#include "talus/core/petsc_compat.hpp"
#include "talus/dem/body_template.hpp"
#include "talus/dem/materials.hpp"

namespace talus::dem {

struct WallContact {
  Vec3 normal;        // unit, from the wall towards the sphere centre
  PetscReal overlap;  // > 0 when touching
  Vec3 point;         // the wall point nearest to the sphere centre
};

// Planes (the walls of a box: in the pour nearly every wall candidate) are evaluated inline,
// with no virtual call; the other shapes through touch_shape and surface_velocity. The two
// virtual calls per sphere-wall candidate and step (the contact pass) and per sphere and wall
// at each neighbour-list build were 1.6 % of a 10,000-sphere pour's time (perf).
class Wall {
 public:
  virtual ~Wall() = default;
  // Contact geometry with a sphere; false when the sphere is farther than `margin` from
  // touching (so the neighbour list can keep near walls with margin = skin).
  bool touch(const Vec3 &centre, PetscReal radius, PetscReal margin, WallContact *c) const {
    if (!plane_) return touch_shape(centre, radius, margin, c);
    // A half-space: spheres on the side of the normal touch it when closer than their radius.
    const PetscReal s = (centre - origin_).dot(plane_normal_);
    if (s >= radius + margin) return false;
    *c = {plane_normal_, radius - s, centre - s * plane_normal_};
    return true;
  }
  // Velocity of the wall surface at `point` (translation, plus spin for a cylinder).
  Vec3 velocity_at(const Vec3 &point) const { return spins_ ? surface_velocity(point) : velocity_; }
  // Moves the wall by its prescribed velocity over dt.
  void advance(PetscReal dt) { origin_ += dt * velocity_; }
  // A restarted run puts the wall back where the checkpoint found it.
  void set_motion(const Vec3 &origin, const Vec3 &velocity) {
    origin_ = origin;
    velocity_ = velocity;
  }

  const std::string &name() const { return name_; }
  int material() const { return material_; }
  const Vec3 &velocity() const { return velocity_; }
  const Vec3 &origin() const { return origin_; }

 protected:
  Wall(std::string name, int material, const Vec3 &origin, const Vec3 &velocity)
      : name_(std::move(name)), material_(material), origin_(origin), velocity_(velocity) {}
  // A plane wall: the spheres' side is along the unit `normal`.
  void set_plane(const Vec3 &normal) { plane_ = true, plane_normal_ = normal; }
  // A wall whose surface moves other than by its translation (set: surface_velocity is called).
  void set_spinning() { spins_ = true; }
  // The shapes other than planes.
  virtual bool touch_shape(const Vec3 &centre, PetscReal radius, PetscReal margin,
                           WallContact *c) const {
    return false;
  }
  virtual Vec3 surface_velocity(const Vec3 &point) const { return velocity_; }
  std::string name_;
  int material_;
  Vec3 origin_;
  Vec3 velocity_;

 private:
  bool plane_ = false, spins_ = false;
  Vec3 plane_normal_ = Vec3::UnitZ();
};

std::unique_ptr<Wall> make_plane_wall(std::string name, int material, const Vec3 &point,
                                      const Vec3 &normal, const Vec3 &velocity = Vec3::Zero());
std::unique_ptr<Wall> make_rectangle_wall(std::string name, int material, const Vec3 &centre,
                                          const Vec3 &half_edge_u, const Vec3 &half_edge_v,
                                          const Vec3 &velocity = Vec3::Zero());
std::unique_ptr<Wall> make_cylinder_wall(std::string name, int material, const Vec3 &axis_start,
                                         const Vec3 &axis, PetscReal radius, PetscReal length,
                                         bool inside, PetscReal spin,
                                         const Vec3 &velocity = Vec3::Zero());

// Reads the walls named by -dem_walls (see above) and appends them to `walls`.
PetscErrorCode read_walls(MPI_Comm comm, const MaterialTable &materials,
                          std::vector<std::unique_ptr<Wall>> *walls);

}  // namespace talus::dem
