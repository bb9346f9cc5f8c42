# Scene segmentation (the paper's section 3.3): ground (gravity-aligned V-disparity, tracked, grown
# over superpixels), negative obstacles, U-disparity obstacles with classes and stable ids, and the
# best free direction.
sov_add_component(sov_segmentation
  SOURCES src/gravity.cpp src/ground_plane.cpp src/ground_labels.cpp src/negative_obstacles.cpp
          src/obstacles.cpp src/u_disparity.cpp src/region_merge.cpp
          src/object_properties.cpp src/object_tracker.cpp src/wall_planes.cpp src/free_space.cpp src/object_feet.cpp src/segmentation_stage.cpp
  PUBLIC_DEPS sov_fusion sov_stage sov_scene sov_recording sov_common OpenCV::core Eigen3::Eigen
  PRIVATE_DEPS OpenCV::imgproc)
