#include "sov/sim/renderer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <thread>
#include <vector>

#include "rng.h"
#include "texture.h"

namespace sov::sim {
namespace {

using Eigen::Vector3d;

constexpr int kTile = 32;
constexpr double kNear = 0.05;  // metres along z; nearer surfaces are not rendered
constexpr double kInf = std::numeric_limits<double>::infinity();

/// Sun direction (world, unit) and the shading model: ambient + diffuse.
const Vector3d kSun = Vector3d(0.35, -0.45, 0.82).normalized();
constexpr double kAmbient = 0.4;
constexpr double kDiffuse = 0.6;

struct Slab {
  double t_near = -kInf, t_far = kInf;
  int axis_near = 0, axis_far = 0;
};

inline Slab slab(const Vector3d& lo, const Vector3d& hi, const Vector3d& o, const Vector3d& inv) {
  Slab s;
  for (int i = 0; i < 3; ++i) {
    double t1 = (lo[i] - o[i]) * inv[i], t2 = (hi[i] - o[i]) * inv[i];
    if (t1 > t2) std::swap(t1, t2);
    if (t1 > s.t_near) s.t_near = t1, s.axis_near = i;
    if (t2 < s.t_far) s.t_far = t2, s.axis_far = i;
  }
  return s;
}

/// Unit normal along `axis` facing against the ray direction.
inline Vector3d facing_normal(int axis, const Vector3d& d) {
  Vector3d n = Vector3d::Zero();
  n[axis] = d[axis] > 0 ? -1.0 : 1.0;
  return n;
}

/// Nearest entry of the ray into a solid primitive beyond kNear and before *t; updates *t and *n.
inline bool intersect_solid(const Primitive& p, const Vector3d& o, const Vector3d& d, const Vector3d& inv,
                            double* t, Vector3d* n) {
  switch (p.kind) {
    case PrimitiveKind::kBox: {
      const Slab s = slab(p.lo, p.hi, o, inv);
      if (s.t_near > s.t_far || s.t_near < kNear || s.t_near >= *t) return false;
      *t = s.t_near;
      *n = facing_normal(s.axis_near, d);
      return true;
    }
    case PrimitiveKind::kCylinder: {
      bool hit = false;
      const double ox = o.x() - p.lo.x(), oy = o.y() - p.lo.y();
      const double a = d.x() * d.x() + d.y() * d.y();
      if (a > 1e-12) {
        const double b = ox * d.x() + oy * d.y();
        const double c = ox * ox + oy * oy - p.radius * p.radius;
        const double disc = b * b - a * c;
        if (disc >= 0) {
          const double tc = (-b - std::sqrt(disc)) / a;
          const double z = o.z() + tc * d.z();
          if (tc >= kNear && tc < *t && z >= p.lo.z() && z <= p.hi.z()) {
            *t = tc;
            *n = Vector3d(ox + tc * d.x(), oy + tc * d.y(), 0) / p.radius;
            hit = true;
          }
        }
      }
      if (d.z() != 0) {  // the cap facing the ray
        const bool top = d.z() < 0;
        const double tc = ((top ? p.hi.z() : p.lo.z()) - o.z()) / d.z();
        const double px = ox + tc * d.x(), py = oy + tc * d.y();
        if (tc >= kNear && tc < *t && px * px + py * py <= p.radius * p.radius) {
          *t = tc;
          *n = Vector3d(0, 0, top ? 1.0 : -1.0);
          hit = true;
        }
      }
      return hit;
    }
    case PrimitiveKind::kSphere: {
      const Vector3d oc = o - p.lo;
      const double a = d.squaredNorm(), b = oc.dot(d), c = oc.squaredNorm() - p.radius * p.radius;
      const double disc = b * b - a * c;
      if (disc < 0) return false;
      const double tc = (-b - std::sqrt(disc)) / a;
      if (tc < kNear || tc >= *t) return false;
      *t = tc;
      *n = (oc + tc * d) / p.radius;
      return true;
    }
    case PrimitiveKind::kPit: return false;
  }
  return false;
}

/// Conservative pixel rectangle [u0, u1) x [v0, v1) a primitive can cover; false when invisible.
bool screen_bounds(const Primitive& p, const Eigen::Matrix3d& R_cam_world, const Vector3d& o,
                   const CameraModel& cam, double max_range, int* u0, int* v0, int* u1, int* v1) {
  Vector3d lo, hi;
  p.bounds(&lo, &hi);
  double umin = kInf, vmin = kInf, umax = -kInf, vmax = -kInf, zmin = kInf;
  bool behind = false, all_behind = true;
  for (int c = 0; c < 8; ++c) {
    const Vector3d corner((c & 1) ? hi.x() : lo.x(), (c & 2) ? hi.y() : lo.y(), (c & 4) ? hi.z() : lo.z());
    const Vector3d X = R_cam_world * (corner - o);
    zmin = std::min(zmin, X.z());
    if (X.z() < kNear) {
      behind = true;
      continue;
    }
    all_behind = false;
    const double u = cam.f_px * X.x() / X.z() + cam.cx, v = cam.f_px * X.y() / X.z() + cam.cy;
    umin = std::min(umin, u), umax = std::max(umax, u), vmin = std::min(vmin, v), vmax = std::max(vmax, v);
  }
  if (all_behind || zmin > max_range) return false;
  if (behind) {
    *u0 = 0, *v0 = 0, *u1 = cam.width, *v1 = cam.height;
    return true;
  }
  *u0 = std::max(0, static_cast<int>(std::floor(umin)) - 1);
  *v0 = std::max(0, static_cast<int>(std::floor(vmin)) - 1);
  *u1 = std::min(cam.width, static_cast<int>(std::ceil(umax)) + 1);
  *v1 = std::min(cam.height, static_cast<int>(std::ceil(vmax)) + 1);
  return *u0 < *u1 && *v0 < *v1;
}

float sky_radiance(const Vector3d& d) {
  const double elevation = std::clamp(d.z() / d.norm(), 0.0, 1.0);
  return static_cast<float>(0.78 + 0.17 * std::sqrt(elevation));
}

/// Texture coordinates: the two world axes across the surface's dominant normal direction, shifted
/// by the third so that parallel faces at different levels (stair treads) differ.
inline void surface_coords(const Vector3d& p, const Vector3d& n, double* s, double* t) {
  const Vector3d a = n.cwiseAbs();
  if (a.z() >= a.x() && a.z() >= a.y()) {
    *s = p.x() + 0.61 * p.z(), *t = p.y() + 0.37 * p.z();
  } else if (a.x() >= a.y()) {
    *s = p.y() + 0.53 * p.x(), *t = p.z() + 0.29 * p.x();
  } else {
    *s = p.x() + 0.43 * p.y(), *t = p.z() + 0.59 * p.y();
  }
}

struct Context {
  const Scene* scene;
  const SceneSnapshot* snapshot;
  const CameraModel* cam;
  Eigen::Matrix3d R;
  Vector3d o;
  RenderOptions options;
  int tiles_x = 0, tiles_y = 0;
  std::vector<std::vector<int>> solids, pits;  // per tile: indices into snapshot->prims
  View* out;
};

void render_pixel(const Context& c, int tile, int u, int v) {
  const CameraModel& cam = *c.cam;
  const double xn = (u + 0.5 - cam.cx) / cam.f_px, yn = (v + 0.5 - cam.cy) / cam.f_px;
  const Vector3d d = c.R.col(0) * xn + c.R.col(1) * yn + c.R.col(2);  // camera z component 1: t = depth
  const Vector3d inv = d.cwiseInverse();
  const auto& prims = c.snapshot->prims;
  double t = c.scene->max_range_m;
  Vector3d n(0, 0, 1);
  int hit_prim = -1;  // -1 sky, -2 ground
  for (int i : c.solids[tile]) {
    if (intersect_solid(prims[i].prim, c.o, d, inv, &t, &n)) hit_prim = i;
  }
  if (d.z() < 0) {
    const double tg = -c.o.z() / d.z();
    if (tg >= kNear && tg < t) {
      const double px = c.o.x() + tg * d.x(), py = c.o.y() + tg * d.y();
      int pit = -1;
      for (int i : c.pits[tile]) {
        const Primitive& p = prims[i].prim;
        if (px >= p.lo.x() && px <= p.hi.x() && py >= p.lo.y() && py <= p.hi.y()) {
          pit = i;
          break;
        }
      }
      if (pit < 0) {
        t = tg, n = Vector3d(0, 0, 1), hit_prim = -2;
      } else {  // inside the hole: where the ray leaves the pit's box is earth (a wall or the floor)
        const Slab s = slab(prims[pit].prim.lo, prims[pit].prim.hi, c.o, inv);
        if (s.t_far < t) t = s.t_far, n = facing_normal(s.axis_far, d), hit_prim = pit;
      }
    }
  }
  const int idx = v * cam.width + u;
  float radiance;
  int id;
  float depth;
  if (hit_prim == -1) {
    radiance = sky_radiance(d);
    id = kSkyId;
    depth = 0;
  } else {
    const Vector3d p = c.o + t * d;
    const Material* m = &c.scene->ground;
    Vector3d local = p;
    std::uint32_t tex_seed = m->texture_seed;
    if (hit_prim >= 0) {
      const int oi = prims[hit_prim].object_index;
      const SimObject& obj = c.scene->objects[oi];
      m = &obj.material;
      local -= c.snapshot->displacement[oi];
      tex_seed = m->texture_seed + 7919u * static_cast<std::uint32_t>(obj.id);
      id = obj.id;
    } else {
      id = kGroundId;
    }
    const Vector3d view = (p - c.options.lod_origin).normalized();
    const double cos_incidence = std::max(std::abs(n.dot(view)), 0.15);
    const double footprint = t / (cam.f_px * cos_incidence);
    double s, q;
    surface_coords(local, n, &s, &q);
    const float tex = fractal_noise(s, q, tex_seed, m->wavelength_m, footprint);
    const double shade = kAmbient + kDiffuse * std::max(0.0, n.dot(kSun));
    radiance = static_cast<float>(m->albedo * (1.0 + m->contrast * tex) * shade);
    depth = static_cast<float>(t);
  }
  float value = radiance * 255.0f;
  if (c.options.noise_key != 0) {
    const std::uint32_t h = hash2(u, v,
                                  static_cast<std::uint32_t>(c.options.noise_key) ^
                                      static_cast<std::uint32_t>(c.options.noise_key >> 32));
    // Sum of two uniforms: triangular on [-1, 1), standard deviation 1/sqrt(6).
    const float tri = static_cast<float>((h & 0xffffu) + (h >> 16)) * (1.0f / 65536.0f) - 1.0f;
    value += tri * static_cast<float>(c.options.noise_sigma_grey * 2.449489742783178);
  }
  c.out->grey.ptr<std::uint8_t>()[idx] = static_cast<std::uint8_t>(std::clamp(value + 0.5f, 0.0f, 255.0f));
  c.out->depth.ptr<float>()[idx] = depth;
  c.out->ids.ptr<std::int32_t>()[idx] = id;
}

void render_tile_rows(const Context& c, int first_row, int step) {
  const CameraModel& cam = *c.cam;
  for (int ty = first_row; ty < c.tiles_y; ty += step) {
    for (int tx = 0; tx < c.tiles_x; ++tx) {
      const int tile = ty * c.tiles_x + tx;
      const int v1 = std::min(cam.height, (ty + 1) * kTile), u1 = std::min(cam.width, (tx + 1) * kTile);
      for (int v = ty * kTile; v < v1; ++v) {
        for (int u = tx * kTile; u < u1; ++u) render_pixel(c, tile, u, v);
      }
    }
  }
}

}  // namespace

CameraModel CameraModel::for_size(int width, int height) {
  CameraModel c;
  c.width = width;
  c.height = height;
  c.f_px = kFocalAt1280 * width / 1280.0;
  c.cx = width / 2.0;
  c.cy = height / 2.0;
  c.baseline_m = kBaselineM;
  return c;
}

double CameraModel::hfov_deg() const {
  return 2.0 * std::atan(width / (2.0 * f_px)) * 180.0 / 3.14159265358979323846;
}

View render_view(const Scene& scene, const SceneSnapshot& snapshot, const CameraModel& camera,
                 const Eigen::Isometry3d& T_world_cam, const RenderOptions& options) {
  View out;
  out.grey.create(camera.height, camera.width, CV_8UC1);
  out.depth.create(camera.height, camera.width, CV_32FC1);
  out.ids.create(camera.height, camera.width, CV_32SC1);
  Context c{&scene, &snapshot, &camera, T_world_cam.linear(), T_world_cam.translation(), options, 0, 0,
            {},     {},        &out};
  c.tiles_x = (camera.width + kTile - 1) / kTile;
  c.tiles_y = (camera.height + kTile - 1) / kTile;
  c.solids.resize(static_cast<std::size_t>(c.tiles_x) * c.tiles_y);
  c.pits.resize(c.solids.size());
  const Eigen::Matrix3d R_cam_world = c.R.transpose();
  for (std::size_t i = 0; i < snapshot.prims.size(); ++i) {
    const Primitive& p = snapshot.prims[i].prim;
    int u0, v0, u1, v1;
    if (!screen_bounds(p, R_cam_world, c.o, camera, scene.max_range_m, &u0, &v0, &u1, &v1)) continue;
    for (int ty = v0 / kTile; ty <= (v1 - 1) / kTile; ++ty) {
      for (int tx = u0 / kTile; tx <= (u1 - 1) / kTile; ++tx) {
        auto& list = p.kind == PrimitiveKind::kPit ? c.pits : c.solids;
        list[ty * c.tiles_x + tx].push_back(static_cast<int>(i));
      }
    }
  }
  int threads = options.threads > 0 ? options.threads : static_cast<int>(std::thread::hardware_concurrency());
  threads = std::clamp(threads, 1, std::max(1, c.tiles_y));
  if (threads == 1) {
    render_tile_rows(c, 0, 1);
    return out;
  }
  std::vector<std::thread> pool;
  pool.reserve(threads - 1);
  for (int k = 1; k < threads; ++k) pool.emplace_back(render_tile_rows, std::cref(c), k, threads);
  render_tile_rows(c, 0, threads);
  for (std::thread& th : pool) th.join();
  return out;
}

Eigen::Isometry3d cam1_pose(const Eigen::Isometry3d& T_world_cam0, double baseline_m) {
  return T_world_cam0 * Eigen::Translation3d(baseline_m, 0, 0);
}

void render_stereo(const Scene& scene, const SceneSnapshot& snapshot, const CameraModel& camera,
                   const Eigen::Isometry3d& T_world_cam0, int threads, std::uint64_t noise_key, View* left,
                   View* right) {
  const Eigen::Isometry3d T_world_cam1 = cam1_pose(T_world_cam0, camera.baseline_m);
  RenderOptions o;
  o.threads = threads;
  o.lod_origin = (T_world_cam0.translation() + T_world_cam1.translation()) / 2;
  o.noise_key = noise_key;
  *left = render_view(scene, snapshot, camera, T_world_cam0, o);
  o.noise_key = noise_key == 0 ? 0 : mix64(noise_key);
  *right = render_view(scene, snapshot, camera, T_world_cam1, o);
}

}  // namespace sov::sim
