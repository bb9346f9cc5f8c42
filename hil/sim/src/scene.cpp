#include "sov/sim/scene.h"

#include <algorithm>

namespace sov::sim {

void Primitive::bounds(Eigen::Vector3d* lo_out, Eigen::Vector3d* hi_out) const {
  switch (kind) {
    case PrimitiveKind::kBox:
    case PrimitiveKind::kPit:
      *lo_out = lo;
      *hi_out = hi;
      return;
    case PrimitiveKind::kCylinder:
      *lo_out = Eigen::Vector3d(lo.x() - radius, lo.y() - radius, lo.z());
      *hi_out = Eigen::Vector3d(lo.x() + radius, lo.y() + radius, hi.z());
      return;
    case PrimitiveKind::kSphere:
      *lo_out = lo - Eigen::Vector3d::Constant(radius);
      *hi_out = lo + Eigen::Vector3d::Constant(radius);
      return;
  }
}

SimObject& Scene::add(scene::ObjectClass object_class, std::string label, const Material& material) {
  SimObject& o = objects.emplace_back();
  o.id = static_cast<int>(objects.size());
  o.object_class = object_class;
  o.label = std::move(label);
  o.material = material;
  return o;
}

SceneSnapshot Scene::at(double t_s) const {
  SceneSnapshot s;
  s.t_s = t_s;
  s.displacement.reserve(objects.size());
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const SimObject& o = objects[i];
    const Eigen::Vector3d shift = o.displacement(t_s);
    s.displacement.push_back(shift);
    for (const Primitive& p : o.parts) {
      PlacedPrimitive placed{p, static_cast<int>(i)};
      placed.prim.lo += shift;
      placed.prim.hi += shift;
      s.prims.push_back(placed);
    }
  }
  return s;
}

Primitive make_box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  return Primitive{PrimitiveKind::kBox, lo.cwiseMin(hi), lo.cwiseMax(hi), 0};
}

Primitive make_cylinder(double x, double y, double radius, double z0, double z1) {
  return Primitive{PrimitiveKind::kCylinder, {x, y, std::min(z0, z1)}, {x, y, std::max(z0, z1)}, radius};
}

Primitive make_sphere(const Eigen::Vector3d& centre, double radius) {
  return Primitive{PrimitiveKind::kSphere, centre, centre, radius};
}

Primitive make_pit(double x0, double x1, double y0, double y1, double depth_m) {
  return Primitive{PrimitiveKind::kPit,
                   {std::min(x0, x1), std::min(y0, y1), -depth_m},
                   {std::max(x0, x1), std::max(y0, y1), 0.0},
                   0};
}

}  // namespace sov::sim
