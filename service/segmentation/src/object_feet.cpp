#include "object_feet.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

#include "parallel_chunks.h"
#include "sov/scene/labels.h"

namespace sov::segmentation {
namespace {

constexpr int kMinColumnsPerStripe = 160;  // a stripe: at least this many columns (parallel_chunks.h)
constexpr int kMaxFaceRows = 32;           // the most of GroundConfig::feet_face_rows a column keeps
constexpr int kFaceSpan = 8;
constexpr int kBusyBlock = 16;  // columns a busy row's idle-block test covers (two vectors)               //
                                // columns either side for the face's orientation

enum Mode : std::uint16_t { kFree = 0, kFace = 1, kFoot = 2 };  ///< a column's, in modes
using Column = FeetColumn;
using Foot = FootSpan;

/// The median of the disparities of the last `rows` pixels labelled `id` (with a disparity) in
/// column u at and above row v, looking at most kMaxFaceRows * 2 rows up; 0 with fewer than 3.
float face_disparity(const cv::Mat& labels, const cv::Mat& disparity, int u, int v, std::uint16_t id,
                     int rows) {
  std::array<float, kMaxFaceRows> values{};
  int n = 0;
  for (int r = v; r >= 0 && r > v - 2 * kMaxFaceRows && n < rows; --r) {
    const float d = disparity.at<float>(r, u);
    if (labels.at<std::uint16_t>(r, u) == id && d > 0) values[static_cast<std::size_t>(n++)] = d;
  }
  if (n < 3) return 0;
  auto mid = values.begin() + n / 2;
  std::nth_element(values.begin(), mid, values.begin() + n);
  if (n % 2 == 1) return *mid;
  return (*mid + *std::max_element(values.begin(), mid)) / 2;  // an even count: the two middle ones
}

}  // namespace

void touch_feet_buffers(ObstacleFeetBuffers& buffers, int width) {
  const auto w = static_cast<std::size_t>(std::max(0, width));
  buffers.standing.assign(65536, -1);
  buffers.up_col.assign(w, 0.0f);
  buffers.columns.assign(w, FeetColumn{});
  buffers.modes.assign(w, kFree);
  buffers.face_memo.assign(w, FaceMemo{});
}

void extend_obstacle_feet(cv::Mat& labels, const cv::Mat& disparity,
                          const pipeline::RectifiedGeometry& geometry,
                          const std::optional<GroundModel>& ground, const GroundConfig& config,
                          std::vector<scene::SceneObject>& objects, ObstacleFeetBuffers* buffers) {
  if (labels.empty() || disparity.size() != labels.size() || disparity.type() != CV_32FC1 || !ground ||
      !(geometry.f_px > 0) || !(geometry.baseline_m > 0) || !(ground->d > 0)) {
    return;
  }
  ObstacleFeetBuffers local;
  ObstacleFeetBuffers& buf = buffers != nullptr ? *buffers : local;
  // Label -> index in objects for the standing obstacles, -1 for every other label. All -1
  // between calls: the entries set here are reset on the way out.
  std::vector<std::int32_t>& standing = buf.standing;
  if (standing.size() != 65536) standing.assign(65536, -1);
  bool any = false;
  for (std::size_t k = 0; k < objects.size(); ++k) {
    const int id = objects[k].id;
    if (objects[k].object_class != scene::ObjectClass::kNegative && !objects[k].head_height && id > 0 &&
        id <= scene::kMaxObjectLabel) {
      standing[static_cast<std::size_t>(id)] = static_cast<std::int32_t>(k), any = true;
    }
  }
  const auto reset_standing = [&] {
    for (const scene::SceneObject& o : objects) {
      if (o.id > 0 && o.id <= scene::kMaxObjectLabel) standing[static_cast<std::size_t>(o.id)] = -1;
    }
  };
  if (!any) return;  // (no entry set)
  const int face_rows = std::clamp(config.feet_face_rows, 1, kMaxFaceRows);
  // Where the face meets the ground in the column lies between two rows: the row of the point
  // straight under the face's lowest labelled point, exact for a face across the line of sight
  // (seen by a camera pitched down it recedes as it goes down, its disparity falling by about
  // 0.01 px a row at 3 m), too high for the others (down a column the face comes nearer); and the
  // row where the plane's disparity reaches the face's, exact for a face along the line of sight (a
  // wall beside the path, whose disparity stays the same down a column), too low for the others.
  // Which one: the face's disparity along the image row, d' (u - cx) / d, is 0 across the line of
  // sight and 1 along it (d proportional to u - cx); the contact is interpolated by it.
  const GroundModel& g = *ground;
  const double fb = geometry.f_px * geometry.baseline_m, inv_f = 1.0 / geometry.f_px;
  const int w = labels.cols, h = labels.rows;
  struct Contact {
    double height_m;  ///< of the face's lowest labelled point
    float row;        ///< the row of its contact with the ground (pixel centre convention)
  };
  const auto contact_of = [&](int u, int v, float d, float along) {
    const double z = fb / d, x_n = (u + 0.5 - geometry.cx) * inv_f;
    const Eigen::Vector3d X(x_n * z, (v + 0.5 - geometry.cy) * inv_f * z, z);
    const double height = g.height(X);
    const Eigen::Vector3d foot = X - height * g.up;
    double below = foot.z() > 1e-3 ? geometry.f_px * foot.y() / foot.z() + geometry.cy : 1e9;
    // The plane's disparity along the column, -fb (up . r) / d, reaches d where up . r = -d g.d / fb.
    double crossing = below;
    if (std::abs(g.up.y()) > 1e-3)
      crossing = geometry.f_px * (-d * g.d / fb - g.up.x() * x_n - g.up.z()) / g.up.y() + geometry.cy;
    crossing = std::max(crossing, below);
    return Contact{height, static_cast<float>(std::min(1e9, below + along * (crossing - below)))};
  };

  // up . r of pixel (u, v): a column's term plus a row's.
  std::vector<float>& up_col = buf.up_col;
  up_col.resize(static_cast<std::size_t>(w));
  for (int u = 0; u < w; ++u)
    up_col[static_cast<std::size_t>(u)] =
        static_cast<float>(g.up.x() * (u + 0.5 - geometry.cx) * inv_f + g.up.z());

  // Each column carries its state down the rows: stripes of columns run in parallel, each with
  // its own lowest row of every object, joined by the maximum.
  std::vector<Column>& columns = buf.columns;
  columns.assign(static_cast<std::size_t>(w), Column{});
  std::vector<std::uint16_t>& modes = buf.modes;
  modes.assign(static_cast<std::size_t>(w), kFree);
  buf.face_memo.assign(static_cast<std::size_t>(w), FaceMemo{});
  const Chunks stripes(w, kMinColumnsPerStripe);
  std::vector<int>& stripe_lowest = buf.stripe_lowest;
  stripe_lowest.assign(static_cast<std::size_t>(stripes.count) * objects.size(), -1);
  if (buf.stripe_feet.size() < static_cast<std::size_t>(stripes.count))
    buf.stripe_feet.resize(static_cast<std::size_t>(stripes.count));
  parallel_chunks(stripes, [&](int stripe, int u_begin, int u_end) {
    int* lowest = stripe_lowest.data() + static_cast<std::size_t>(stripe) * objects.size();
    std::vector<Foot>& feet = buf.stripe_feet[static_cast<std::size_t>(stripe)];
    feet.clear();
    // face_disparity, remembered per column for the last row and object asked: a face's end and
    // its neighbours' at kFaceSpan (along_share) ask for the same ones along an object's lower
    // edge. Exact: the stripe's labels do not change during its walk (its feet are written after).
    const auto face_of = [&](int u, int v, std::uint16_t id) {
      FaceMemo& memo = buf.face_memo[static_cast<std::size_t>(u)];
      if (memo.v != v || memo.id != id)
        memo = {v, id, face_disparity(labels, disparity, u, v, id, face_rows)};
      return memo.d;
    };
    const auto end_foot = [&](const Column& c, int u, int v_end) {
      if (c.valid > 0 && static_cast<float>(c.support) >= config.feet_min_share * static_cast<float>(c.valid))
        feet.push_back({u, c.start, v_end, static_cast<std::size_t>(standing[c.id])});
      modes[static_cast<std::size_t>(u)] = kFree;
    };
    // How far the face at column u runs along the line of sight (0 across, 1 along; 0.5 unknown),
    // from the faces of the same object kFaceSpan columns either side.
    const auto along_share = [&](int u, int v, const Column& c) {
      float est[2] = {0, 0};
      int at[2] = {u, u};
      for (int side = 0; side < 2; ++side) {
        const int n = side == 0 ? u - kFaceSpan : u + kFaceSpan;
        if (n < u_begin || n >= u_end) continue;  // (the labels of other stripes change meanwhile)
        const float d = face_of(n, v, c.id);
        if (d > 0) est[side] = d, at[side] = n;
      }
      if (at[0] == at[1]) return 0.5f;
      if (at[0] == u) est[0] = c.face_disp;
      if (at[1] == u) est[1] = c.face_disp;
      const float slope = (est[1] - est[0]) / static_cast<float>(at[1] - at[0]);
      return std::clamp(
          slope * (static_cast<float>(u) + 0.5f - static_cast<float>(geometry.cx)) / c.face_disp, 0.0f, 1.0f);
    };
    for (int v = 0; v < h; ++v) {
      const auto* lrow = labels.ptr<std::uint16_t>(v);
      const float* drow = disparity.ptr<float>(v);
      const float* prev_drow = disparity.ptr<float>(std::max(0, v - 1));
      const float prev_up_row =
          static_cast<float>(g.up.y() * (std::max(0, v - 1) + 0.5 - geometry.cy) * inv_f);
      const std::uint16_t* next1 = v + 1 < h ? labels.ptr<std::uint16_t>(v + 1) : nullptr;
      const std::uint16_t* next2 = v + 2 < h ? labels.ptr<std::uint16_t>(v + 2) : nullptr;
      // A pixel with no object's label in a column carrying no face changes nothing: a stripe's
      // row without another (most rows of most stripes) is skipped by one vectorised test, and so
      // is each block of kBusyBlock columns without one in the other rows. (l + 1) >> 1 in 16 bits
      // is 0 for kLabelNone and kLabelGround only.
      const auto busy = [&](int u0, int u1) {
        std::uint16_t bits = 0;
        for (int u = u0; u < u1; ++u) {
          bits |= static_cast<std::uint16_t>(
              modes[static_cast<std::size_t>(u)] |
              static_cast<std::uint16_t>(static_cast<std::uint16_t>(lrow[u] + 1) >> 1));
        }
        return bits != 0;
      };
      if (!busy(u_begin, u_end)) continue;
      for (int block = u_begin; block < u_end; block += kBusyBlock) {
        const int block_end = std::min(block + kBusyBlock, u_end);
        if (!busy(block, block_end)) continue;
        for (int u = block; u < block_end; ++u) {
          const std::uint16_t l = lrow[u];
          std::uint16_t& mode = modes[static_cast<std::size_t>(u)];
          const bool object = l != scene::kLabelNone && l != scene::kLabelGround;
          if (!object && mode == kFree) continue;
          Column& c = columns[static_cast<std::size_t>(u)];
          if (object) {
            if (standing[l] < 0) {
              mode = kFree;  // a hanging object, a hole, or no object of this frame
            } else {
              c.id = l, mode = kFace;  // a gap in the face's labels that ends in it again is no foot
            }
            continue;
          }
          const float d = drow[u];
          if (mode == kFace) {
            // A gap of a row or two in the face's labels (a 2x2 block the fused model lacks) is none
            // of its foot: the face goes on under it.
            if ((next1 != nullptr && next1[u] == c.id) || (next2 != nullptr && next2[u] == c.id)) continue;
            // The first row under the face's labels: its disparity, and how high it is there. (A
            // look at the last labelled pixel's own height first: most gaps in a face's labels are
            // high above the ground, and the face's median costs a walk up the column.)
            mode = kFree;
            const float d_last = prev_drow[u];
            if (d_last > 0 &&
                (up_col[static_cast<std::size_t>(u)] + prev_up_row) * static_cast<float>(fb) / d_last +
                        static_cast<float>(g.d) >
                    2 * config.feet_max_height_m) {
              continue;
            }
            c.face_disp = face_of(u, v - 1, c.id);
            if (!(c.face_disp > 0)) continue;
            const Contact contact = contact_of(u, v - 1, c.face_disp, along_share(u, v - 1, c));
            if (contact.height_m > config.feet_max_height_m) continue;
            mode = kFoot, c.start = v, c.valid = c.support = 0, c.contact_v = contact.row;
          }
          if (static_cast<float>(v) + 0.5f >= c.contact_v) {
            end_foot(c, u, v);  // the face meets the ground here
            continue;
          }
          if (d > 0) {
            ++c.valid;
            if (std::abs(d - c.face_disp) <= config.feet_tolerance_px) ++c.support;
          }
        }
      }
    }
    for (int u = u_begin; u < u_end; ++u) {
      Column& c = columns[static_cast<std::size_t>(u)];
      if (modes[static_cast<std::size_t>(u)] == kFoot) end_foot(c, u, h);  // the image's bottom cuts the foot
    }
    for (const Foot& f : feet) {
      const auto id = static_cast<std::uint16_t>(objects[f.k].id);
      for (int v = f.v0; v < f.v1; ++v) {
        auto& l = labels.at<std::uint16_t>(v, f.u);
        if (l == scene::kLabelGround || l == scene::kLabelNone) l = id;
      }
      lowest[f.k] = std::max(lowest[f.k], f.v1 - 1);
    }
  });
  std::vector<int>& lowest = buf.lowest;
  lowest.assign(objects.size(), -1);
  for (int stripe = 0; stripe < stripes.count; ++stripe) {
    for (std::size_t k = 0; k < objects.size(); ++k) {
      lowest[k] = std::max(lowest[k], stripe_lowest[static_cast<std::size_t>(stripe) * objects.size() + k]);
    }
  }
  for (std::size_t k = 0; k < objects.size(); ++k) {
    if (lowest[k] >= 0) objects[k].bbox[3] = std::max(objects[k].bbox[3], static_cast<double>(lowest[k] + 1));
  }
  reset_standing();
}

}  // namespace sov::segmentation
