// Plane, rectangle and cylinder walls and their options (see include/talus/dem/walls.hpp).
#include "talus/dem/walls.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "talus/core/options.hpp"

namespace talus::dem {

namespace {

// A half-space, evaluated by Wall::touch itself (inline).
class PlaneWall final : public Wall {
 public:
  PlaneWall(std::string name, int material, const Vec3 &point, const Vec3 &normal,
            const Vec3 &velocity)
      : Wall(std::move(name), material, point, velocity) {
    set_plane(normal.normalized());
  }
};

// A finite rectangle, touched from both sides, its edges and corners included: the contact
// is with the rectangle's point nearest to the sphere centre.
class RectangleWall final : public Wall {
 public:
  RectangleWall(std::string name, int material, const Vec3 &centre, const Vec3 &u, const Vec3 &v,
                const Vec3 &velocity)
      : Wall(std::move(name), material, centre, velocity),
        u_(u.normalized()), v_(v.normalized()), half_u_(u.norm()), half_v_(v.norm()),
        normal_(u.cross(v).normalized()) {}
  bool touch_shape(const Vec3 &c, PetscReal r, PetscReal margin, WallContact *out) const override {
    const Vec3 d = c - origin_;
    const PetscReal a = std::clamp(d.dot(u_), -half_u_, half_u_);
    const PetscReal b = std::clamp(d.dot(v_), -half_v_, half_v_);
    const Vec3 q = origin_ + a * u_ + b * v_;
    const Vec3 gap = c - q;
    const PetscReal dist = gap.norm();
    if (dist >= r + margin) return false;
    // A centre exactly on the rectangle has no direction: push along the face normal.
    *out = {dist > 0 ? Vec3(gap / dist) : normal_, r - dist, q};
    return true;
  }

 private:
  Vec3 u_, v_;
  PetscReal half_u_, half_v_;
  Vec3 normal_;
};

// A cylinder surface of radius R about the axis through origin_ along axis_; spheres inside
// touch it when rho + r > R, spheres outside when rho < R + r (rho: distance to the axis).
class CylinderWall final : public Wall {
 public:
  CylinderWall(std::string name, int material, const Vec3 &start, const Vec3 &axis, PetscReal R,
               PetscReal length, bool inside, PetscReal spin, const Vec3 &velocity)
      : Wall(std::move(name), material, start, velocity), axis_(axis.normalized()), radius_(R),
        length_(length), inside_(inside), spin_(spin) {
    set_spinning();
  }
  bool touch_shape(const Vec3 &c, PetscReal r, PetscReal margin, WallContact *out) const override {
    const Vec3 d = c - origin_;
    const PetscReal along = d.dot(axis_);
    if (length_ > 0 && (along < 0 || along > length_)) return false;
    const Vec3 w = d - along * axis_;
    const PetscReal rho = w.norm();
    if (rho == 0) return false;  // on the axis: no direction (and far from the wall)
    const Vec3 radial = w / rho;
    const PetscReal overlap = inside_ ? rho + r - radius_ : radius_ + r - rho;
    if (overlap <= -margin) return false;
    *out = {inside_ ? Vec3(-radial) : radial, overlap, origin_ + along * axis_ + radius_ * radial};
    return true;
  }
  Vec3 surface_velocity(const Vec3 &p) const override {
    return velocity_ + spin_ * axis_.cross(p - origin_);
  }

 private:
  Vec3 axis_;
  PetscReal radius_, length_;
  bool inside_;
  PetscReal spin_;
};

}  // namespace

std::unique_ptr<Wall> make_plane_wall(std::string name, int material, const Vec3 &point,
                                      const Vec3 &normal, const Vec3 &velocity) {
  return std::make_unique<PlaneWall>(std::move(name), material, point, normal, velocity);
}
std::unique_ptr<Wall> make_rectangle_wall(std::string name, int material, const Vec3 &centre,
                                          const Vec3 &u, const Vec3 &v, const Vec3 &velocity) {
  return std::make_unique<RectangleWall>(std::move(name), material, centre, u, v, velocity);
}
std::unique_ptr<Wall> make_cylinder_wall(std::string name, int material, const Vec3 &start,
                                         const Vec3 &axis, PetscReal radius, PetscReal length,
                                         bool inside, PetscReal spin, const Vec3 &velocity) {
  return std::make_unique<CylinderWall>(std::move(name), material, start, axis, radius, length,
                                        inside, spin, velocity);
}

PetscErrorCode read_walls(MPI_Comm comm, const MaterialTable &materials,
                          std::vector<std::unique_ptr<Wall>> *walls) {
  std::string list;
  PetscFunctionBeginUser;
  PetscOptionsBegin(comm, "", "DEM walls", "");
  PetscCall(opt::string(PetscOptionsObject, "-dem_walls",
                        "Comma-separated wall names; each has -dem_wall_<name>_type and its "
                        "geometry options",
                        list, &list));
  std::stringstream names(list);
  for (std::string name; std::getline(names, name, ',');) {
    if (name.empty()) continue;
    const std::string p = "-dem_wall_" + name + "_";
    std::string type = "plane", side = "inside", material = materials.names().back();
    PetscReal point[3] = {0, 0, 0}, normal[3] = {0, 0, 1}, u[3] = {1, 0, 0}, v[3] = {0, 1, 0};
    PetscReal axis[3] = {0, 0, 1}, velocity[3] = {0, 0, 0};
    PetscReal radius = 1.0, length = 0.0, spin = 0.0;
    const PetscReal zero[3] = {0, 0, 0}, ez[3] = {0, 0, 1}, ex[3] = {1, 0, 0}, ey[3] = {0, 1, 0};
    PetscCall(opt::choice(PetscOptionsObject, (p + "type").c_str(), "Wall type",
                          {"plane", "rectangle", "cylinder"}, type, &type));
    PetscCall(opt::real_list(PetscOptionsObject, (p + "point").c_str(),
                             "Plane point, rectangle centre or cylinder axis start (m)", zero,
                             point));
    PetscCall(opt::real_list(PetscOptionsObject, (p + "velocity").c_str(),
                             "Prescribed translation velocity (m/s)", zero, velocity));
    PetscCall(opt::choice(PetscOptionsObject, (p + "material").c_str(), "Wall material",
                          materials.names(), material, &material));
    const int m = materials.index(material);
    const Vec3 x(point[0], point[1], point[2]), vel(velocity[0], velocity[1], velocity[2]);
    if (type == "plane") {
      PetscCall(opt::real_list(PetscOptionsObject, (p + "normal").c_str(),
                               "Plane normal, towards the particles", ez, normal));
      const Vec3 n(normal[0], normal[1], normal[2]);
      PetscCheck(n.norm() > 0, comm, PETSC_ERR_USER_INPUT,
                 "Option %snormal is the zero vector; give the direction towards the particles",
                 p.c_str());
      walls->push_back(make_plane_wall(name, m, x, n, vel));
    } else if (type == "rectangle") {
      PetscCall(opt::real_list(PetscOptionsObject, (p + "edge_u").c_str(),
                               "Rectangle half-edge vector u (m)", ex, u));
      PetscCall(opt::real_list(PetscOptionsObject, (p + "edge_v").c_str(),
                               "Rectangle half-edge vector v (m)", ey, v));
      const Vec3 eu(u[0], u[1], u[2]), ev(v[0], v[1], v[2]);
      PetscCheck(eu.cross(ev).norm() > 1e-12 * eu.norm() * ev.norm() && eu.norm() > 0, comm,
                 PETSC_ERR_USER_INPUT,
                 "Options %sedge_u and %sedge_v must be non-zero and not parallel", p.c_str(),
                 p.c_str());
      walls->push_back(make_rectangle_wall(name, m, x, eu, ev, vel));
    } else {
      PetscCall(opt::real_list(PetscOptionsObject, (p + "axis").c_str(), "Cylinder axis", ez,
                               axis));
      PetscCall(opt::real(PetscOptionsObject, (p + "radius").c_str(), "Cylinder radius (m)",
                          radius, &radius, opt::Positive));
      PetscCall(opt::real(PetscOptionsObject, (p + "length").c_str(),
                          "Cylinder length along the axis from its start (m); 0 = infinite",
                          length, &length, opt::NonNegative));
      PetscCall(opt::choice(PetscOptionsObject, (p + "side").c_str(),
                            "Particles inside or outside the cylinder", {"inside", "outside"},
                            side, &side));
      PetscCall(opt::real(PetscOptionsObject, (p + "spin").c_str(),
                          "Angular velocity about the axis (rad/s, right-handed)", spin, &spin));
      const Vec3 a(axis[0], axis[1], axis[2]);
      PetscCheck(a.norm() > 0, comm, PETSC_ERR_USER_INPUT,
                 "Option %saxis is the zero vector; give the cylinder's axis direction",
                 p.c_str());
      walls->push_back(make_cylinder_wall(name, m, x, a, radius, length, side == "inside", spin, vel));
    }
  }
  PetscOptionsEnd();
  PetscFunctionReturn(PETSC_SUCCESS);
}

}  // namespace talus::dem
