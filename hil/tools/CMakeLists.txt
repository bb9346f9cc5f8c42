sov_add_executable(sov-dataset
  SOURCES sov_dataset_main.cpp
  DEPS sov_datasets sov_common)
sov_add_executable(sov-eval-disparity
  SOURCES sov_eval_disparity_main.cpp
  DEPS sov_eval sov_recording sov_common OpenCV::imgcodecs)
sov_add_executable(sov-view
  SOURCES sov_view_main.cpp
  DEPS sov_recording sov_scene sov_common OpenCV::imgcodecs OpenCV::imgproc)
sov_add_executable(sov-bench-disparity
  SOURCES sov_bench_disparity_main.cpp
  DEPS sov_pipeline sov_recording sov_common OpenCV::core)
sov_add_executable(sov-eval-trajectory
  SOURCES sov_eval_trajectory_main.cpp
  DEPS sov_eval sov_recording sov_common)
sov_add_executable(sov-bench-egomotion
  SOURCES sov_bench_egomotion_main.cpp
  DEPS sov_egomotion sov_pipeline sov_eval sov_recording sov_common)
sov_add_executable(sov-eval-fusion
  SOURCES sov_eval_fusion_main.cpp
  DEPS sov_fusion sov_pipeline sov_eval sov_sim sov_recording sov_common)
sov_add_executable(sov-eval-scene
  SOURCES sov_eval_scene_main.cpp
  DEPS sov_eval sov_sim sov_scene sov_recording sov_common OpenCV::imgcodecs)
sov_add_executable(sov-eval-footprint
  SOURCES sov_eval_footprint_main.cpp
  DEPS sov_pipeline sov_eval sov_scene sov_recording sov_common OpenCV::core)
sov_add_executable(sov-belt-play
  SOURCES sov_belt_play_main.cpp
  DEPS sov_belt_output sov_belt_link sov_scene sov_common)

sov_add_executable(sov-audio-render
  SOURCES sov_audio_render_main.cpp
  DEPS sov_audio sov_scene sov_common)
