sov_add_executable(sov-dataset
  SOURCES sov_dataset_main.cpp
  DEPS sov_datasets sov_common)
sov_add_executable(sov-eval-disparity
  SOURCES sov_eval_disparity_main.cpp
  DEPS sov_eval sov_recording sov_common OpenCV::imgcodecs)
sov_add_executable(sov-view
  SOURCES sov_view_main.cpp
  DEPS sov_recording sov_scene sov_common OpenCV::imgcodecs OpenCV::imgproc)
sov_add_executable(sov-eval-fusion
  SOURCES sov_eval_fusion_main.cpp
  DEPS sov_fusion sov_pipeline sov_eval sov_sim sov_recording sov_common)
