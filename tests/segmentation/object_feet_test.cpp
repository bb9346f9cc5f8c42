// The feet of obstacles: ground-labelled pixels under an obstacle whose disparity stays the
// obstacle's are its foot; the ground beyond, whose disparity grows every row, is not.

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "object_feet.h"
#include "sov/scene/labels.h"

namespace sov::segmentation {
namespace {

TEST(ObjectFeet, AVerticalFaceReachesTheGroundAndTheGroundStaysGround) {
  // 100 x 100: ground disparity 20 + 0.1 * v on every row (a plane's slope); a box face at
  // disparity 30 in columns 40..59, rows 20..79, labelled 7 down to row 59 (its points above the
  // ground band), ground-labelled below.
  cv::Mat disparity(100, 100, CV_32FC1), labels(100, 100, CV_16UC1, cv::Scalar(scene::kLabelGround));
  for (int v = 0; v < 100; ++v) {
    for (int u = 0; u < 100; ++u) {
      const bool face = u >= 40 && u < 60 && v >= 20 && v < 80;
      disparity.at<float>(v, u) = face ? 30.0f : 20.0f + 0.1f * static_cast<float>(v);
      if (face && v < 60) labels.at<std::uint16_t>(v, u) = 7;
    }
  }
  std::vector<scene::SceneObject> objects(1);
  objects[0].id = 7;
  objects[0].bbox[0] = 40, objects[0].bbox[1] = 20, objects[0].bbox[2] = 60, objects[0].bbox[3] = 60;
  extend_obstacle_feet(labels, disparity, objects);
  for (int v = 60; v < 80; ++v) EXPECT_EQ(labels.at<std::uint16_t>(v, 50), 7) << v;
  // Below the face the ground's disparity (28.0 at row 80) is 2 px off: the walk stops.
  for (int v = 80; v < 100; ++v) EXPECT_EQ(labels.at<std::uint16_t>(v, 50), scene::kLabelGround) << v;
  EXPECT_EQ(labels.at<std::uint16_t>(70, 30), scene::kLabelGround) << "beside the box";
  EXPECT_EQ(objects[0].bbox[3], 80);
}

TEST(ObjectFeet, HangingAndNegativeObjectsGetNoFoot) {
  cv::Mat disparity(50, 50, CV_32FC1, cv::Scalar(10.0f)),
      labels(50, 50, CV_16UC1, cv::Scalar(scene::kLabelGround));
  labels(cv::Rect(10, 5, 10, 10)).setTo(3);  // a sign
  labels(cv::Rect(30, 5, 10, 10)).setTo(4);  // a hole's pixels
  std::vector<scene::SceneObject> objects(2);
  objects[0].id = 3, objects[0].head_height = true, objects[0].bbox[3] = 15;
  objects[1].id = 4, objects[1].object_class = scene::ObjectClass::kNegative, objects[1].bbox[3] = 15;
  extend_obstacle_feet(labels, disparity, objects);
  EXPECT_EQ(labels.at<std::uint16_t>(30, 15), scene::kLabelGround);
  EXPECT_EQ(labels.at<std::uint16_t>(30, 35), scene::kLabelGround);
  EXPECT_EQ(objects[0].bbox[3], 15);
  EXPECT_EQ(objects[1].bbox[3], 15);
}

}  // namespace
}  // namespace sov::segmentation
