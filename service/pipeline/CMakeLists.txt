sov_add_component(sov_pipeline
  SOURCES src/rectify_stage.cpp src/disparity_stage.cpp src/pipeline.cpp
  PUBLIC_DEPS sov_stage sov_egomotion sov_fusion sov_segmentation sov_common sov_recording sov_scene OpenCV::core OpenCV::imgproc OpenCV::calib3d)
