#include "sov/sim/scenarios.h"

#include <algorithm>
#include <string>

#include "rng.h"

namespace sov::sim {
namespace {

using Eigen::Vector3d;
using scene::ObjectClass;

constexpr double kPathHalfWidth = 0.5;  // solids keep out of |x| < this before the walk's end
constexpr double kAhead = 25;           // content reaches this far beyond the walk's end

/// FNV-1a: a name hash that is the same on every platform (std::hash is not).
std::uint64_t fnv1a(std::string_view s) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (char c : s) h = (h ^ static_cast<unsigned char>(c)) * 0x100000001b3ULL;
  return h;
}

/// Scene construction helpers shared by the scenarios.
class Builder {
 public:
  Builder(std::string_view name, std::uint64_t seed, const WalkInfo& walk)
      : r(mix64(seed) ^ fnv1a(name)), w(walk) {
    s.scenario = std::string(name);
    s.ground = Material{0.45f, 0.45f, 0.8f, static_cast<std::uint32_t>(r.next())};
  }

  Rng r;
  WalkInfo w;
  Scene s;

  double end() const { return w.end_y_m; }
  /// First y where solids may stand on the path.
  double on_path_from() const { return w.end_y_m + 1.5; }

  Material mat(double albedo_lo, double albedo_hi, float contrast, float wavelength) {
    return Material{static_cast<float>(r.uniform(albedo_lo, albedo_hi)), contrast, wavelength,
                    static_cast<std::uint32_t>(r.next())};
  }

  SimObject& box(ObjectClass c, const std::string& label, const Vector3d& lo, const Vector3d& hi,
                 const Material& m) {
    SimObject& o = s.add(c, label, m);
    o.parts.push_back(make_box(lo, hi));
    return o;
  }
  void wall(double x0, double x1, double y0, double y1, double height) {
    box(ObjectClass::kWall, "wall", {x0, y0, 0}, {x1, y1, height}, mat(0.5, 0.7, 0.4f, 1.2f));
  }
  void crate(double xc, double yc, double wx, double wy, double h) {
    box(ObjectClass::kObstacle, "box", {xc - wx / 2, yc - wy / 2, 0}, {xc + wx / 2, yc + wy / 2, h},
        mat(0.3, 0.7, 0.5f, 0.3f));
  }
  void random_crate(double xc, double yc) {
    crate(xc, yc, r.uniform(0.4, 0.9), r.uniform(0.4, 0.8), r.uniform(0.5, 1.1));
  }
  void pole(double x, double y) {
    SimObject& o = s.add(ObjectClass::kObstacle, "pole", mat(0.25, 0.4, 0.4f, 0.2f));
    o.parts.push_back(make_cylinder(x, y, r.uniform(0.04, 0.08), 0, r.uniform(2.4, 3.5)));
  }
  /// A sign board hanging with its lower edge 1.2-1.6 m above the ground and nothing below.
  void sign(double x0, double x1, double y) {
    const double lower = r.uniform(1.2, 1.6), h = r.uniform(0.35, 0.6), t = r.uniform(0.04, 0.1);
    SimObject& o = box(ObjectClass::kObstacle, "sign", {x0, y, lower}, {x1, y + t, lower + h},
                       mat(0.6, 0.85, 0.3f, 0.25f));
    o.head_height = true;
  }
  /// A tree beside the path with a branch reaching over it to x_tip at head height.
  void tree_with_branch(double side, double y, double x_tip) {
    const double x_trunk = side * r.uniform(1.6, 2.3), radius = r.uniform(0.12, 0.2);
    SimObject& trunk = s.add(ObjectClass::kObstacle, "tree", mat(0.2, 0.35, 0.6f, 0.3f));
    trunk.parts.push_back(make_cylinder(x_trunk, y, radius, 0, r.uniform(3.0, 4.0)));
    const double lower = r.uniform(1.2, 1.6), thick = r.uniform(0.08, 0.15), deep = r.uniform(0.15, 0.4);
    SimObject& b = box(ObjectClass::kObstacle, "branch", {x_trunk - side * radius, y - deep / 2, lower},
                       {x_tip, y + deep / 2, lower + thick}, mat(0.2, 0.35, 0.6f, 0.2f));
    b.head_height = true;
  }
  void pit(const std::string& label, double x0, double x1, double y0, double y1, double depth) {
    SimObject& o = s.add(ObjectClass::kNegative, label, mat(0.25, 0.4, 0.5f, 0.4f));
    o.parts.push_back(make_pit(x0, x1, y0, y1, depth));
  }
  void pothole(double xc, double yc) {
    const double wx = r.uniform(0.4, 0.9), wy = r.uniform(0.4, 0.9);
    pit("pothole", xc - wx / 2, xc + wx / 2, yc - wy / 2, yc + wy / 2, r.uniform(0.08, 0.25));
  }
  /// Stairs going down from y0 along +y: n steps, then a landing, inside a stair well.
  void stairs_down(double xc, double width, double y0, int n, double rise, double tread) {
    SimObject& o = s.add(ObjectClass::kNegative, "stairs_down", mat(0.4, 0.55, 0.4f, 0.5f));
    const double x0 = xc - width / 2, x1 = xc + width / 2, depth = n * rise, y_end = y0 + n * tread + 3.0;
    o.parts.push_back(make_pit(x0, x1, y0, y_end, depth));
    for (int k = 1; k < n; ++k) {  // tread k has its top at -k * rise
      o.parts.push_back(make_box({x0, y0 + (k - 1) * tread, -depth}, {x1, y0 + k * tread, -k * rise}));
    }
  }
  /// A person (legs, torso, head) crossing the path: at x = 0, y = y_cross at time t_cross.
  void person(double y_cross, double t_cross, double speed, double direction) {
    SimObject& o = s.add(ObjectClass::kObstacle, "person", mat(0.2, 0.6, 0.5f, 0.2f));
    o.velocity = Vector3d(direction * speed, 0, 0);
    o.t_ref_s = t_cross;
    const double hw = r.uniform(0.18, 0.24);
    o.parts.push_back(make_box({-0.75 * hw, y_cross - 0.1, 0}, {0.75 * hw, y_cross + 0.1, 0.85}));
    o.parts.push_back(make_box({-hw, y_cross - 0.13, 0.85}, {hw, y_cross + 0.13, 1.5}));
    o.parts.push_back(make_sphere({0, y_cross + 0.0, 1.62}, 0.11));
  }
  /// A person crossing a few metres ahead of the walker at a random time of the walk.
  void crossing_person(double t_cross) {
    const double y = t_cross * w.speed_mps + r.uniform(2.8, 4.5);
    person(y, t_cross, r.uniform(0.8, 1.5), r.sign());
  }
  /// x of a solid placed beside the path, at distance lo..hi from its centre line.
  double beside(double lo, double hi) { return r.sign() * r.uniform(std::max(lo, kPathHalfWidth + 0.3), hi); }
};

void street(Builder& b) {
  const double wall_x = b.r.uniform(1.6, 2.0), kerb_x = -b.r.uniform(2.0, 2.4), far = b.end() + kAhead;
  b.wall(wall_x, wall_x + 0.3, -5, far + 20, b.r.uniform(3, 4));
  b.pit("kerb", -12, kerb_x, -5, far + 20, b.r.uniform(0.12, 0.16));
  for (double y = b.r.uniform(2, 5); y < far; y += b.r.uniform(5, 8)) b.pole(kerb_x + 0.3, y);
  for (double y = b.r.uniform(3, 6); y < far; y += b.r.uniform(6, 10)) {
    b.crate(wall_x - 0.35, y, 0.5, 0.5, b.r.uniform(0.8, 1.0));
  }
  b.sign(0.6, wall_x, b.r.uniform(3, 6));  // sticks out of the wall at head height
  b.pothole(b.r.uniform(-0.4, 0.4), b.r.uniform(2.5, b.end() + 4));
  b.random_crate(b.r.uniform(-0.3, 0.3), b.on_path_from() + b.r.uniform(1, 2.5));
  b.sign(-0.5, 0.4, b.on_path_from() + b.r.uniform(3, 5));
  b.crossing_person(b.r.uniform(0.2, 0.7) * b.w.duration_s);
}

void boxes_and_poles(Builder& b) {
  const double far = b.end() + kAhead;
  for (double y = b.r.uniform(1.5, 3); y < far; y += b.r.uniform(1.5, 3)) {
    if (b.r.coin()) {
      b.random_crate(b.beside(0.8, 2.5), y);
    } else {
      b.pole(b.beside(0.6, 2.5), y);
    }
  }
  b.random_crate(b.r.uniform(-0.4, 0.4), b.on_path_from() + b.r.uniform(0.5, 2));
  b.pole(b.r.uniform(-0.5, 0.5), b.on_path_from() + b.r.uniform(2.5, 4));
}

void head_height(Builder& b) {
  const double far = b.end() + kAhead;
  for (double y = b.r.uniform(2, 4); y < far; y += b.r.uniform(4, 7)) {
    const double side = b.r.sign();
    b.tree_with_branch(side, y, side * b.r.uniform(0.6, 1.2));
  }
  const double side = b.r.sign();
  b.tree_with_branch(side, b.on_path_from() + b.r.uniform(0.5, 2), -side * b.r.uniform(0.0, 0.5));
  b.sign(b.r.uniform(-0.8, -0.3), b.r.uniform(0.3, 0.8), b.on_path_from() + b.r.uniform(3, 4.5));
}

void holes_and_dropoffs(Builder& b) {
  const double drop_y = b.end() + b.r.uniform(2.5, 4);
  for (double y = b.r.uniform(2, 3); y < drop_y - 1.5; y += b.r.uniform(2, 4)) {
    b.pothole(b.r.uniform(-1.5, 1.5), y);
  }
  const double mx = b.r.uniform(-1.2, 1.2), my = b.r.uniform(2, std::max(2.5, drop_y - 1.5));
  b.pit("missing_cover", mx - 0.3, mx + 0.3, my - 0.3, my + 0.3, b.r.uniform(1.0, 1.5));
  if (b.r.coin()) {
    b.pit("kerb_down", -15, 15, drop_y, drop_y + 20, b.r.uniform(0.15, 0.2));
  } else {
    b.pit("platform_edge", -15, 15, drop_y, drop_y + 20, b.r.uniform(0.9, 1.3));
  }
}

void stairs_down(Builder& b) {
  const double y0 = b.end() + b.r.uniform(2, 3.5), width = b.r.uniform(2.0, 3.0);
  const double wall_x = b.r.uniform(1.8, 2.4);
  b.wall(wall_x, wall_x + 0.3, -5, b.end() + kAhead, b.r.uniform(2.5, 4));
  b.stairs_down(b.r.uniform(-0.3, 0.3), width, y0, 6 + static_cast<int>(b.r.next() % 5),
                b.r.uniform(0.15, 0.18), b.r.uniform(0.28, 0.32));
  b.pole(-width / 2 - 0.6, y0 - 0.5);
}

void people_crossing(Builder& b) {
  const int n = 3 + static_cast<int>(b.r.next() % 2);
  for (int i = 0; i < n; ++i) b.crossing_person(b.w.duration_s * (i + b.r.uniform(0.1, 0.9)) / n);
  b.wall(-b.r.uniform(3, 4) - 0.3, -b.r.uniform(2.6, 3.0), -5, b.end() + kAhead, 3);
}

void wall_shoreline(Builder& b) {
  const double far = b.end() + kAhead, base = b.r.uniform(1.2, 1.5);
  for (double y = -5; y < far;) {
    const double len = b.r.uniform(4, 10), recess = b.r.coin() ? b.r.uniform(0.1, 0.5) : 0.0;
    b.wall(base + recess, base + recess + 0.3, y, y + len, b.r.uniform(2.5, 4));
    y += len;
  }
  b.wall(-b.r.uniform(3.2, 3.8), -b.r.uniform(2.8, 3.1), -5, far, 3);
  b.crate(base - 0.3, b.r.uniform(3, 8), 0.6, 1.2, 0.5);
  const double y_across = b.on_path_from() + b.r.uniform(1.5, 3.5);
  b.wall(b.r.uniform(-1.0, -0.5), base, y_across, y_across + 0.3, 2.5);  // a corner: go round it left
}

void cluttered(Builder& b) {
  const double far = b.end() + kAhead;
  for (double y = b.r.uniform(1, 2); y < far; y += b.r.uniform(0.8, 1.6)) {
    if (b.r.uniform() < 0.6) {
      b.random_crate(b.beside(0.8, 2.4), y);
    } else {
      b.pole(b.beside(0.6, 2.4), y);
    }
  }
  // A wall of boxes across the path ahead with one gap 0.95-1.3 m wide somewhere in it.
  const double y = b.on_path_from() + b.r.uniform(1, 2.5), gap = b.r.uniform(0.95, 1.3);
  const double gap_x = b.r.uniform(-1.2, 1.2);
  for (double x = -3; x < 3;) {
    const double wx = b.r.uniform(0.5, 0.9);
    if (x + wx > gap_x - gap / 2 && x < gap_x + gap / 2) {
      x = gap_x + gap / 2;
      continue;
    }
    b.crate(x + wx / 2, y, wx, b.r.uniform(0.4, 0.8), b.r.uniform(0.6, 1.2));
    x += wx;
  }
  b.sign(gap_x - 0.5, gap_x + 0.5, y - 1.5);
  b.crossing_person(b.r.uniform(0.3, 0.8) * b.w.duration_s);
}

struct Entry {
  ScenarioInfo info;
  void (*build)(Builder&);
};

const std::vector<Entry>& entries() {
  static const std::vector<Entry> k = {
      {{"street", "a bit of everything: wall shoreline, kerb, poles, bins, signs, a pothole, a person"},
       street},
      {{"boxes_and_poles", "boxes and poles on both sides, a box and a pole on the path ahead"},
       boxes_and_poles},
      {{"head_height", "tree branches and a sign at head height (lower edge 1.2-1.6 m), nothing below"},
       head_height},
      {{"holes_and_dropoffs", "potholes, a missing manhole cover, a kerb or platform edge down ahead"},
       holes_and_dropoffs},
      {{"stairs_down", "stairs going down across the path ahead, a wall on the right"}, stairs_down},
      {{"people_crossing", "3-4 people walking across the path ahead"}, people_crossing},
      {{"wall_shoreline", "a wall with recesses along the path, a corner ahead to go round"}, wall_shoreline},
      {{"cluttered", "dense boxes and poles, a row of boxes ahead with one gap of 0.95-1.3 m"}, cluttered},
  };
  return k;
}

}  // namespace

const std::vector<ScenarioInfo>& list_scenarios() {
  static const std::vector<ScenarioInfo> k = [] {
    std::vector<ScenarioInfo> v;
    for (const Entry& e : entries()) v.push_back(e.info);
    return v;
  }();
  return k;
}

Result<Scene> build_scenario(std::string_view name, std::uint64_t seed, const WalkInfo& walk) {
  for (const Entry& e : entries()) {
    if (e.info.name != name) continue;
    Builder b(name, seed, walk);
    e.build(b);
    return std::move(b.s);
  }
  return make_error(ErrorCode::kInvalidInput,
                    "unknown scenario '" + std::string(name) + "' (sov-sim --list)");
}

}  // namespace sov::sim
