// The feet of obstacles: the pixels under a standing obstacle's lowest labelled pixels, down to the
// row where the ground plane's disparity reaches the face's, are its foot when their disparity is
// mostly the face's; the ground beyond the contact, and the ground seen under an object that does
// not reach it, stay ground.

#include <array>
#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "object_feet.h"
#include "sov/scene/labels.h"

namespace sov::segmentation {
namespace {

/// A 1280x720 camera (f 700 px, baseline 0.15 m) level, 1.6 m above a level ground.
struct Camera {
  Camera() {
    geometry.size = {1280, 720};
    geometry.f_px = 700, geometry.cx = 640, geometry.cy = 360, geometry.baseline_m = 0.15;
    GroundModel g;
    g.d = 1.6;
    g.complete_frame();
    ground = g;
  }
  /// The row of the point `height_m` above the ground at depth z (pixel centre v + 0.5).
  int row(double height_m, double z) const {
    return static_cast<int>(std::floor(geometry.cy + geometry.f_px * (1.6 - height_m) / z - 0.5));
  }
  float ground_disparity(int v) const {
    return static_cast<float>(geometry.baseline_m * (v + 0.5 - geometry.cy) / 1.6);
  }
  pipeline::RectifiedGeometry geometry;
  std::optional<GroundModel> ground;
};

/// The disparity of a level ground with a box face at depth z over columns u0..u1 from height
/// h0 to 1 m, plus `noise` px alternating in sign row by row; labels: ground, the face labelled
/// `id` from label_from_m up, ground below.
struct Scene {
  Scene(const Camera& cam, int u0, int u1, double z, double h0, double label_from_m, float noise, int id)
      : disparity(720, 1280, CV_32FC1), labels(720, 1280, CV_16UC1, cv::Scalar(scene::kLabelGround)) {
    const auto face = static_cast<float>(cam.geometry.f_px * cam.geometry.baseline_m / z);
    const int top = cam.row(1.0, z), bottom = cam.row(h0, z), labelled = cam.row(label_from_m, z);
    for (int v = 0; v < 720; ++v) {
      const float n = v % 2 == 0 ? noise : -noise;
      for (int u = 0; u < 1280; ++u) {
        const bool on_face = u >= u0 && u < u1 && v >= top && v <= bottom;
        disparity.at<float>(v, u) = (on_face ? face : std::max(0.0f, cam.ground_disparity(v))) + n;
        if (v < cam.row(0.0, 1e3)) labels.at<std::uint16_t>(v, u) = scene::kLabelNone;  // the sky
        if (on_face && v <= labelled) labels.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(id);
      }
    }
    objects.resize(1);
    objects[0].id = id;
    objects[0].bbox[0] = u0, objects[0].bbox[1] = top, objects[0].bbox[2] = u1,
    objects[0].bbox[3] = labelled + 1;
  }
  cv::Mat disparity, labels;
  std::vector<scene::SceneObject> objects;
};

TEST(ObjectFeet, AFaceStandingOnTheGroundKeepsItsFootDownToTheContactDespiteNoise) {
  // A box 4 m ahead, its points labelled from 0.15 m up; the disparity a pixel off every other
  // row (the noise that stopped the former walk, at 0.4 px, in its first rows).
  const Camera cam;
  Scene s(cam, 600, 680, 4.0, 0.0, 0.15, 0.9f, 7);
  extend_obstacle_feet(s.labels, s.disparity, cam.geometry, cam.ground, GroundConfig{}, s.objects);
  const int contact = cam.row(0.0, 4.0);
  for (int v = cam.row(0.14, 4.0); v < contact - 1; ++v)
    EXPECT_EQ(s.labels.at<std::uint16_t>(v, 640), 7) << v;
  for (int v = contact + 2; v < 720; ++v)
    EXPECT_EQ(s.labels.at<std::uint16_t>(v, 640), scene::kLabelGround) << "beyond the contact, row " << v;
  EXPECT_EQ(s.labels.at<std::uint16_t>(cam.row(0.05, 4.0), 560), scene::kLabelGround) << "beside the box";
  EXPECT_NEAR(s.objects[0].bbox[3], contact, 2);
}

TEST(ObjectFeet, UnlabelledPixelsInTheFootAreTheObjectsToo) {
  const Camera cam;
  Scene s(cam, 600, 680, 3.5, 0.0, 0.15, 0.2f, 5);
  const int gap_from = cam.row(0.12, 3.5), gap_to = cam.row(0.08, 3.5);
  s.labels(cv::Rect(600, gap_from, 80, gap_to - gap_from)).setTo(scene::kLabelNone);
  extend_obstacle_feet(s.labels, s.disparity, cam.geometry, cam.ground, GroundConfig{}, s.objects);
  for (int v = cam.row(0.14, 3.5); v < cam.row(0.01, 3.5); ++v)
    EXPECT_EQ(s.labels.at<std::uint16_t>(v, 620), 5) << v;
}

TEST(ObjectFeet, AnObjectThatDoesNotReachTheGroundGetsNoFoot) {
  // A face hanging from 0.25 m: the rows under it see the ground behind it, whose disparity is a
  // pixel or more under the face's in most of them (only those just above the contact are near it).
  const Camera cam;
  Scene s(cam, 600, 680, 4.0, 0.25, 0.25, 0.0f, 9);
  extend_obstacle_feet(s.labels, s.disparity, cam.geometry, cam.ground, GroundConfig{}, s.objects);
  for (int v = cam.row(0.24, 4.0); v < 720; ++v)
    EXPECT_EQ(s.labels.at<std::uint16_t>(v, 640), scene::kLabelGround) << v;
  EXPECT_EQ(s.objects[0].bbox[3], cam.row(0.25, 4.0) + 1);
}

TEST(ObjectFeet, AFaceLabelledOnlyHighAboveTheGroundGetsNoFoot) {
  // The face reaches the ground, but its labels end 0.5 m up (feet_max_height_m): no guess of a
  // foot that far.
  const Camera cam;
  Scene s(cam, 600, 680, 4.0, 0.0, 0.5, 0.0f, 4);
  extend_obstacle_feet(s.labels, s.disparity, cam.geometry, cam.ground, GroundConfig{}, s.objects);
  EXPECT_EQ(s.labels.at<std::uint16_t>(cam.row(0.3, 4.0), 640), scene::kLabelGround);
  EXPECT_EQ(s.objects[0].bbox[3], cam.row(0.5, 4.0) + 1);
}

/// A camera 1.6 m up pitched down by 12 deg over a level ground with a face across the line of
/// sight (3 m ahead of the camera, columns 300..500) and a wall beside the path (x = 1.2 m, 1 m
/// tall): ray-cast disparity, labels from 0.15 m up, ground below. Per column, the true contact:
/// the first row under the face that sees the ground.
struct PitchedScene {
  PitchedScene()
      : disparity(720, 1280, CV_32FC1), labels(720, 1280, CV_16UC1, cv::Scalar(scene::kLabelGround)) {
    geometry.size = {1280, 720};
    geometry.f_px = 700, geometry.cx = 640, geometry.cy = 360, geometry.baseline_m = 0.15;
    const double p = 12.0 * 3.14159265358979 / 180.0;
    GroundModel g;
    g.up = Eigen::Vector3d(0, -std::cos(p), -std::sin(p));
    g.d = 1.6;
    g.complete_frame();
    ground = g;
    contact.assign(1280, -1);
    for (int v = 0; v < 720; ++v) {
      for (int u = 0; u < 1280; ++u) {
        const Eigen::Vector3d r((u + 0.5 - 640) / 700.0, (v + 0.5 - 360) / 700.0, 1.0);
        double t = g.up.dot(r) < 0 ? -g.d / g.up.dot(r) : 1e9;  // the ground
        int id = 0;
        const auto face = [&](double t_face, int face_id) {
          const double hgt = g.height(Eigen::Vector3d(t_face * r));
          if (t_face > 0 && t_face < t && hgt >= 0 && hgt <= 1.0) t = t_face, id = face_id;
        };
        if (u >= 300 && u < 500) face(3.0 / g.forward.dot(r), 7);
        if (r.x() > 0) face(1.2 / r.x(), 8);
        disparity.at<float>(v, u) = t < 1e8 ? static_cast<float>(105.0 / t) : 0.0f;
        if (t >= 1e8) labels.at<std::uint16_t>(v, u) = scene::kLabelNone;
        if (id != 0 && g.height(Eigen::Vector3d(t * r)) >= 0.15)
          labels.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(id);
        if (id == 0 && t < 1e8 && v > 0 && contact[static_cast<std::size_t>(u)] < 0 &&
            last[static_cast<std::size_t>(u)] != 0)
          contact[static_cast<std::size_t>(u)] = v;
        last[static_cast<std::size_t>(u)] = id;
      }
    }
    objects.resize(2);
    objects[0].id = 7, objects[1].id = 8;
    objects[1].object_class = scene::ObjectClass::kWall;
  }
  pipeline::RectifiedGeometry geometry;
  std::optional<GroundModel> ground;
  cv::Mat disparity, labels;
  std::vector<int> contact;
  std::array<int, 1280> last{};
  std::vector<scene::SceneObject> objects;
};

TEST(ObjectFeet, TheFootEndsAtTheContactOfAFaceAcrossAndOfAWallAlongTheLineOfSight) {
  // Under a camera pitched down the face across the line of sight recedes as it goes down and the
  // wall beside the path does not: the plane's disparity reaches the face's lowest labelled
  // disparity rows under the first's contact, the point straight under its lowest labelled point
  // is rows above the second's. Both feet end within a row or two of the true contact.
  PitchedScene s;
  extend_obstacle_feet(s.labels, s.disparity, s.geometry, s.ground, GroundConfig{}, s.objects);
  int checked_face = 0, checked_wall = 0;
  for (int u = 320; u < 1260; u += 20) {
    const int c = s.contact[static_cast<std::size_t>(u)];
    // No contact in view, the face's edge, or the wall more than 5 m away.
    if (c < 0 || c >= 718 || (u >= 480 && u < 820)) continue;
    const auto id = u < 500 ? 7 : 8;
    int end = c - 30;
    while (end < 720 && s.labels.at<std::uint16_t>(end, u) != scene::kLabelGround) ++end;
    EXPECT_NEAR(end, c, 2) << "column " << u << " id " << id;
    ++(id == 7 ? checked_face : checked_wall);
  }
  EXPECT_GT(checked_face, 5);
  EXPECT_GT(checked_wall, 5);
}

TEST(ObjectFeet, HangingAndNegativeObjectsGetNoFoot) {
  const Camera cam;
  cv::Mat disparity(720, 1280, CV_32FC1, cv::Scalar(30.0f)),
      labels(720, 1280, CV_16UC1, cv::Scalar(scene::kLabelGround));
  labels(cv::Rect(100, 500, 40, 40)).setTo(3);  // a sign
  labels(cv::Rect(300, 500, 40, 40)).setTo(4);  // a hole's pixels
  std::vector<scene::SceneObject> objects(2);
  objects[0].id = 3, objects[0].head_height = true, objects[0].bbox[3] = 540;
  objects[1].id = 4, objects[1].object_class = scene::ObjectClass::kNegative, objects[1].bbox[3] = 540;
  extend_obstacle_feet(labels, disparity, cam.geometry, cam.ground, GroundConfig{}, objects);
  EXPECT_EQ(labels.at<std::uint16_t>(545, 120), scene::kLabelGround);
  EXPECT_EQ(labels.at<std::uint16_t>(545, 320), scene::kLabelGround);
  EXPECT_EQ(objects[0].bbox[3], 540);
  EXPECT_EQ(objects[1].bbox[3], 540);
}

TEST(ObjectFeet, WithoutAGroundNothingChanges) {
  const Camera cam;
  Scene s(cam, 600, 680, 4.0, 0.0, 0.15, 0.0f, 7);
  const cv::Mat before = s.labels.clone();
  extend_obstacle_feet(s.labels, s.disparity, cam.geometry, std::nullopt, GroundConfig{}, s.objects);
  EXPECT_EQ(cv::countNonZero(before != s.labels), 0);
}

}  // namespace
}  // namespace sov::segmentation
