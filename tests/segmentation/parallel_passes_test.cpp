// The segmentation's parallel passes (parallel_chunks.h) and the lookups that replaced per-pixel
// divisions give the results of the plain serial loops: on one thread and on several alike. The
// buffers the stage keeps from frame to frame change nothing of a frame's result.

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "context.h"
#include "ground_labels.h"
#include "object_feet.h"
#include "parallel_chunks.h"
#include "sov/scene/labels.h"
#include "sov/segmentation/segmentation_stage.h"
#include "synthetic_scene.h"

namespace sov::segmentation {
namespace {

/// Sets OpenCV's worker count for a scope.
class Threads {
 public:
  explicit Threads(int n) : before_(cv::getNumThreads()) { cv::setNumThreads(n); }
  ~Threads() { cv::setNumThreads(before_); }
  Threads(const Threads&) = delete;
  Threads& operator=(const Threads&) = delete;

 private:
  int before_;
};

TEST(ParallelChunks, ChunksCoverTheRangeInOrderWithAtLeastTheLeastWork) {
  for (int n : {0, 1, 7, 100, 8191, 8192, 20000, 1000000}) {
    const Chunks c(n, 1000);
    ASSERT_GE(c.count, 1) << n;
    ASSERT_LE(c.count, Chunks::kMaxChunks) << n;
    EXPECT_EQ(c.begin(0), 0) << n;
    EXPECT_EQ(c.end(c.count - 1), n) << n;
    for (int k = 0; k < c.count; ++k) {
      EXPECT_LE(c.begin(k), c.end(k)) << n;
      if (c.count > 1) {
        EXPECT_GE(c.end(k) - c.begin(k), 1000) << n << " chunk " << k;
      }
      if (k > 0) {
        EXPECT_EQ(c.begin(k), c.end(k - 1)) << n;
      }
    }
  }
}

TEST(ParallelChunks, EveryIndexIsVisitedOnceByItsChunkOnOneThreadAndOnSeveral) {
  const Chunks c(100000, 1000);
  ASSERT_EQ(c.count, Chunks::kMaxChunks);
  for (int threads : {1, 4}) {
    const Threads scope(threads);
    std::vector<int> owner(100000, -1), visits(100000, 0);
    parallel_chunks(c, [&](int chunk, int begin, int end) {
      for (int i = begin; i < end; ++i)
        owner[static_cast<std::size_t>(i)] = chunk, ++visits[static_cast<std::size_t>(i)];
    });
    for (int k = 0; k < c.count; ++k) {
      for (int i = c.begin(k); i < c.end(k); ++i) {
        ASSERT_EQ(owner[static_cast<std::size_t>(i)], k) << threads << " threads, index " << i;
        ASSERT_EQ(visits[static_cast<std::size_t>(i)], 1) << threads << " threads, index " << i;
      }
    }
  }
}

TEST(SideBySide, RunsBothOnceInOrderOnOneThreadAndBothOnSeveral) {
  {
    const Threads scope(1);
    std::vector<int> order;
    side_by_side([&] { order.push_back(1); }, [&] { order.push_back(2); });
    EXPECT_EQ(order, (std::vector<int>{1, 2}));
  }
  {
    const Threads scope(4);
    int first = 0, second = 0;
    side_by_side([&] { ++first; }, [&] { ++second; });
    EXPECT_EQ(first, 1);
    EXPECT_EQ(second, 1);
  }
}

TEST(SideBySide, TheChunkedPassesInsideEachVisitEveryIndexOnceByItsChunk) {
  // Each side runs a chunked pass of its own (nested in the pair's parallel loop): every index of
  // both is visited once, by its chunk, on one thread and on several.
  const Chunks a(50000, 1000), b(30000, 1000);
  for (int threads : {1, 4}) {
    const Threads scope(threads);
    std::vector<int> owner_a(50000, -1), visits_a(50000, 0), owner_b(30000, -1), visits_b(30000, 0);
    auto pass = [](const Chunks& c, std::vector<int>& owner, std::vector<int>& visits) {
      parallel_chunks(c, [&](int chunk, int begin, int end) {
        for (int i = begin; i < end; ++i)
          owner[static_cast<std::size_t>(i)] = chunk, ++visits[static_cast<std::size_t>(i)];
      });
    };
    side_by_side([&] { pass(a, owner_a, visits_a); }, [&] { pass(b, owner_b, visits_b); });
    auto check = [&](const Chunks& c, const std::vector<int>& owner, const std::vector<int>& visits) {
      for (int k = 0; k < c.count; ++k) {
        for (int i = c.begin(k); i < c.end(k); ++i) {
          ASSERT_EQ(owner[static_cast<std::size_t>(i)], k) << threads << " threads, index " << i;
          ASSERT_EQ(visits[static_cast<std::size_t>(i)], 1) << threads << " threads, index " << i;
        }
      }
    };
    check(a, owner_a, visits_a);
    check(b, owner_b, visits_b);
  }
}

TEST(SuperpixelLookup, GivesSuperpixelOfForEveryPixelAndOutside) {
  // 1283 x 721 at scale 8 over a 90 x 160 grid: the last row and columns clamp to the grid's edge.
  FrameContext ctx;
  ctx.geometry.size = {1283, 721};
  ctx.superpixel_scale = 8;
  ctx.superpixels = cv::Mat(90, 160, CV_32SC1);
  for (int r = 0; r < 90; ++r)
    for (int c = 0; c < 160; ++c) ctx.superpixels.at<int>(r, c) = r * 160 + c;
  ctx.superpixel_count = 90 * 160;
  const SuperpixelLookup lookup(ctx);
  for (int v = 0; v < 721; ++v) {
    for (int u = 0; u < 1283; ++u) {
      ASSERT_EQ(lookup.of({u, v}), ctx.superpixel_of({u, v})) << u << "," << v;
      ASSERT_EQ(lookup.row(v)[lookup.column(u)], ctx.superpixel_of({u, v})) << u << "," << v;
    }
  }
  // Past the image's right and bottom edges: the plain formula's clamped answer.
  EXPECT_EQ(lookup.of({1290, 730}), ctx.superpixel_of({1290, 730}));
}

TEST(PaintPoint, TheBlockInsideAndAtTheEdgesIsThePixelAndTheOnesLeftAndAbove) {
  cv::Mat labels = cv::Mat::zeros(6, 7, CV_16UC1);
  paint_point(labels, {3, 2}, 2, std::uint16_t{9});  // inside: (2..3, 1..2)
  paint_point(labels, {0, 0}, 2, std::uint16_t{4});  // the top-left corner: the pixel only
  paint_point(labels, {6, 5}, 2, std::uint16_t{5});  // the bottom-right corner: (5..6, 4..5)
  paint_point(labels, {0, 4}, 2, std::uint16_t{6});  // the left edge: (0, 3..4)
  cv::Mat expected = cv::Mat::zeros(6, 7, CV_16UC1);
  expected(cv::Rect(2, 1, 2, 2)).setTo(9);
  expected.at<std::uint16_t>(0, 0) = 4;
  expected(cv::Rect(5, 4, 2, 2)).setTo(5);
  expected(cv::Rect(0, 3, 1, 2)).setTo(6);
  EXPECT_EQ(cv::countNonZero(labels != expected), 0);
  // A 4-pixel block (scale 4: pixel - 2 .. pixel + 1) takes the general path.
  cv::Mat big = cv::Mat::zeros(6, 7, CV_16UC1);
  paint_point(big, {3, 3}, 4, std::uint16_t{2});
  EXPECT_EQ(cv::countNonZero(big(cv::Rect(1, 1, 4, 4)) == 2), 16);
  EXPECT_EQ(cv::countNonZero(big), 16);
}

/// A frame of the synthetic camera: a level ground 1.6 m under the camera seen in the lower half, a box's
/// face at 4 m (columns box_u0 ... + 200), a grid of superpixels (scale 8, 16 x 16 px each) and points
/// on every 2x2 block.
struct Frame {
  explicit Frame(int box_u0 = 500) {
    geometry = testing::SyntheticScene().context().geometry;  // 1280 x 720, f 700 px, baseline 0.15 m
    const double fb = geometry.f_px * geometry.baseline_m;
    disparity = cv::Mat::zeros(geometry.size, CV_32FC1);
    for (int v = 0; v < 720; ++v) {
      for (int u = 0; u < 1280; ++u) {
        const bool box = u >= box_u0 && u < box_u0 + 200 && v >= 250 && v < 640;  // standing on the ground
        // The ground's disparity with a ripple of +-0.4 px (some of it leaves the label band).
        const double ground = v > 370 ? (v + 0.5 - 360) / 1.6 * 0.15 + 0.4 * std::sin(0.05 * u + 0.3 * v) : 0;
        disparity.at<float>(v, u) = static_cast<float>(box ? fb / 4.0 : ground);
      }
    }
    superpixels = cv::Mat(90, 160, CV_32SC1);
    for (int r = 0; r < 90; ++r)
      for (int c = 0; c < 160; ++c) superpixels.at<int>(r, c) = (r / 2) * 80 + c / 2;
    for (int v = 1; v < 720; v += 2) {
      for (int u = 1; u < 1280; u += 2) {
        const float d = disparity.at<float>(v - 1, u - 1);
        if (!(d > 0)) continue;
        const double z = fb / d;
        fusion::SegmentationPoint p;
        p.p_cam = Eigen::Vector3f(static_cast<float>((u - 640) / 700.0 * z),
                                  static_cast<float>((v - 360) / 700.0 * z), static_cast<float>(z));
        p.pixel = {u, v};
        p.pixel_prev = {static_cast<float>(u) - 1.5f, static_cast<float>(v) + 0.5f};
        points.push_back(p);
      }
    }
    previous = cv::Mat(geometry.size, CV_16UC1, cv::Scalar(scene::kLabelGround));
    previous(cv::Rect(0, 0, 1280, 400)).setTo(scene::kLabelNone);
  }

  struct Result {
    std::vector<std::uint8_t> ground_superpixels, is_ground, in_voi;
    std::vector<float> height;
    cv::Mat labels;
    double foot = 0;
  };

  /// The passes, with the buffers they keep from frame to frame when given (else their own).
  Result run(GroundLabelBuffers* label_buffers = nullptr, ObstacleFeetBuffers* feet_buffers = nullptr,
             cv::Mat* kept_loose = nullptr) const {
    FrameContext ctx;
    ctx.geometry = geometry;
    ctx.disparity = &disparity;
    ctx.points = &points;
    GroundModel g;
    g.d = 1.6;
    g.complete_frame();
    ctx.ground = g;
    ctx.superpixels = superpixels;
    ctx.superpixel_scale = 8;
    ctx.superpixel_count = 45 * 80;
    ctx.previous_labels = &previous;
    Result r;
    r.ground_superpixels = label_ground_points(ctx, GroundConfig{}, SceneVolume{}, label_buffers);
    r.is_ground = ctx.is_ground, r.in_voi = ctx.in_voi, r.height = ctx.height;
    r.labels = cv::Mat::zeros(geometry.size, CV_16UC1);
    cv::Mat own_loose;
    cv::Mat& loose = kept_loose != nullptr ? *kept_loose : own_loose;
    paint_ground(ctx, r.ground_superpixels, GroundConfig{}, r.labels, loose);
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (ctx.is_ground[i] == 0 && ctx.height[i] > 0.15f)
        paint_point(r.labels, points[i].pixel, 2, std::uint16_t{3});
    }
    std::vector<scene::SceneObject> objects(1);
    objects[0].id = 3;
    objects[0].bbox[3] = 400;
    extend_obstacle_feet(r.labels, disparity, geometry, ctx.ground, GroundConfig{}, objects, feet_buffers);
    drop_loose_ground(r.labels, loose);
    r.foot = objects[0].bbox[3];
    return r;
  }

  pipeline::RectifiedGeometry geometry;
  cv::Mat disparity, superpixels, previous;
  std::vector<fusion::SegmentationPoint> points;
};

/// Every output of the passes the same in `a` and `b`.
void expect_same(const Frame::Result& a, const Frame::Result& b) {
  EXPECT_EQ(a.ground_superpixels, b.ground_superpixels);
  EXPECT_EQ(a.is_ground, b.is_ground);
  EXPECT_EQ(a.in_voi, b.in_voi);
  EXPECT_EQ(a.height, b.height);
  EXPECT_EQ(cv::countNonZero(a.labels != b.labels), 0);
  EXPECT_EQ(a.foot, b.foot);
}

TEST(ParallelPasses, GroundLabelsAndFeetAreTheSameOnOneThreadAndOnSeveral) {
  const Frame frame;
  Frame::Result one, several;
  {
    const Threads scope(1);
    one = frame.run();
  }
  {
    const Threads scope(4);
    several = frame.run();
  }
  // The frame exercises every pass: ground and loose ground, the box and its foot.
  ASSERT_GT(std::count(one.is_ground.begin(), one.is_ground.end(), 1), 10000);
  ASSERT_GT(std::count(one.ground_superpixels.begin(), one.ground_superpixels.end(), 1), 100);
  ASSERT_GT(cv::countNonZero(one.labels == 3), 10000);
  ASSERT_GT(cv::countNonZero(one.labels == scene::kLabelGround), 100000);
  ASSERT_GT(one.foot, 400);
  expect_same(one, several);
}

TEST(KeptBuffers, GroundLabelsAndFeetAreTheSameWithTheBuffersOfAnotherFrame) {
  // The buffers are first filled by a frame whose box stands elsewhere (other superpixel votes,
  // loose pixels, columns with a foot), then reused for the frame: its result is the one with
  // fresh buffers.
  const Frame frame, other(200);
  const Frame::Result fresh = frame.run();
  GroundLabelBuffers label_buffers;
  ObstacleFeetBuffers feet_buffers;
  cv::Mat loose;
  const Frame::Result before = other.run(&label_buffers, &feet_buffers, &loose);
  ASSERT_GT(before.foot, 400);
  ASSERT_GT(cv::countNonZero(before.labels != fresh.labels), 10000);  // the other frame differs
  const Frame::Result kept = frame.run(&label_buffers, &feet_buffers, &loose);
  expect_same(kept, fresh);
  // The feet's label table is left all -1 (what the next call assumes).
  ASSERT_EQ(feet_buffers.standing.size(), 65536U);
  EXPECT_EQ(std::count(feet_buffers.standing.begin(), feet_buffers.standing.end(), -1), 65536);
}

TEST(KeptBuffers, TheStageGivesTheSameFramesWithItsBuffersTouchedAtConstructionAndKeepsHeldLabels) {
  // Frames of the synthetic camera with the box moving, through a stage sized at construction
  // and one that is not: the same objects and label images. A label image still held by its
  // reader (the scene log's writer) is never reused for a later frame.
  const Frame first;
  std::vector<cv::Mat> disparities;
  for (int k = 0; k < 6; ++k) disparities.push_back(Frame(300 + 40 * k).disparity);
  SegmentationStage sized(SegmentationConfig{}, std::nullopt, 10.0, first.geometry.size);
  SegmentationStage plain(SegmentationConfig{}, std::nullopt, 10.0);
  std::vector<cv::Mat> held, held_copies;
  for (std::size_t k = 0; k < disparities.size(); ++k) {
    pipeline::DisparityFrame d;
    d.t = static_cast<TimestampNs>(k) * 100000000;
    d.index = static_cast<std::int64_t>(k);
    d.disparity = disparities[k];
    d.geometry = first.geometry;
    SegmentationInput in;
    in.disparity = &d;
    auto a = sized.process(in);
    auto b = plain.process(in);
    ASSERT_TRUE(a.ok()) << k;
    ASSERT_TRUE(b.ok()) << k;
    ASSERT_GT(cv::countNonZero(a->labels == scene::kLabelGround), 100000) << k;
    EXPECT_EQ(cv::countNonZero(a->labels != b->labels), 0) << k;
    ASSERT_EQ(a->objects.size(), b->objects.size()) << k;
    for (std::size_t i = 0; i < a->objects.size(); ++i) {
      EXPECT_EQ(a->objects[i].id, b->objects[i].id) << k;
      for (int c = 0; c < 4; ++c) EXPECT_EQ(a->objects[i].bbox[c], b->objects[i].bbox[c]) << k;
    }
    EXPECT_EQ(a->points, b->points) << k;
    EXPECT_EQ(a->ground_points, b->ground_points) << k;
    if (k % 2 == 0) held.push_back(a->labels), held_copies.push_back(a->labels.clone());
  }
  ASSERT_EQ(held.size(), 3U);
  for (std::size_t k = 0; k < held.size(); ++k) {
    EXPECT_EQ(cv::countNonZero(held[k] != held_copies[k]), 0) << k;
    for (std::size_t j = 0; j < k; ++j) EXPECT_NE(held[k].data, held[j].data) << k << " " << j;
  }
}

}  // namespace
}  // namespace sov::segmentation
