#pragma once
// \brief The simulated world: solid primitives and holes in the ground, grouped into objects with
// stable ids. World frame: x right (east), y forward along the walking path (north), z up, metres;
// the ground is the plane z = 0 except inside pits (holes, drop-offs, stair wells).

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sov/scene/scene_frame.h"

namespace sov::sim {

/// \brief Shape of a primitive.
enum class PrimitiveKind {
  kBox,       ///< solid axis-aligned box [lo, hi]
  kCylinder,  ///< solid vertical cylinder: axis at (lo.x, lo.y) from z = lo.z to z = hi.z, `radius`
  kSphere,    ///< solid sphere: centre lo, `radius`
  kPit,       ///< hole in the ground: open-top box [lo, hi] with hi.z = 0; its inside is rendered
};

/// \brief One piece of geometry, in world coordinates at the object's reference time.
struct Primitive {
  PrimitiveKind kind = PrimitiveKind::kBox;
  Eigen::Vector3d lo = Eigen::Vector3d::Zero();
  Eigen::Vector3d hi = Eigen::Vector3d::Zero();
  double radius = 0;

  /// World axis-aligned bounds of the primitive.
  void bounds(Eigen::Vector3d* lo_out, Eigen::Vector3d* hi_out) const;
};

/// \brief Lambertian surface: albedo (0..1) modulated by band-limited noise of relative `contrast`
/// whose coarsest wavelength is `wavelength_m`.
struct Material {
  float albedo = 0.5f;
  float contrast = 0.3f;
  float wavelength_m = 0.5f;
  std::uint32_t texture_seed = 0;
};

/// \brief A physical object: what gt/objects.jsonl reports, with the geometry it is made of.
struct SimObject {
  int id = 0;  ///< stable over the recording; equals its index in Scene::objects + 1
  scene::ObjectClass object_class = scene::ObjectClass::kObstacle;
  bool head_height = false;  ///< hangs with its lower edge at 1.2-1.6 m and nothing below
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  ///< m/s, world; non-zero = dynamic
  double t_ref_s = 0;                                  ///< time at which `parts` are where they are written
  std::vector<Primitive> parts;
  Material material;
  std::string label;  ///< e.g. "box", "pole", "sign", "pothole", "person"

  bool dynamic() const { return velocity.squaredNorm() > 0; }
  /// World displacement of the object at time t (seconds since the first frame).
  Eigen::Vector3d displacement(double t_s) const { return velocity * (t_s - t_ref_s); }
};

/// \brief A primitive placed at one instant, with the index of its object in Scene::objects.
struct PlacedPrimitive {
  Primitive prim;
  int object_index = 0;
};

/// \brief The world at one instant: every primitive moved to where it is at t_s.
struct SceneSnapshot {
  double t_s = 0;
  std::vector<PlacedPrimitive> prims;
  std::vector<Eigen::Vector3d> displacement;  ///< a row per object, for object-fixed textures
};

/// \brief A scenario's world.
struct Scene {
  std::string scenario;
  Material ground;
  std::vector<SimObject> objects;
  double max_range_m = 60;  ///< surfaces further than this (depth along z) render as sky

  /// Appends an object and gives it the next id (index + 1); returns a reference to it.
  SimObject& add(scene::ObjectClass object_class, std::string label, const Material& material);
  /// Where everything is at t_s (seconds since the first frame).
  SceneSnapshot at(double t_s) const;
};

/// Convenience constructors for primitives.
Primitive make_box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi);
Primitive make_cylinder(double x, double y, double radius, double z0, double z1);
Primitive make_sphere(const Eigen::Vector3d& centre, double radius);
Primitive make_pit(double x0, double x1, double y0, double y1, double depth_m);

}  // namespace sov::sim
