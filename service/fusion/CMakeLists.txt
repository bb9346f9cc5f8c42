# Point-cloud fusion with confidence and soft reset, and dynamic objects (the paper's section 3.2
# (3) and (4)): DynamicsStage and FusionStage around one GlobalModel.
sov_add_component(sov_fusion
  SOURCES src/global_model.cpp src/superpixels.cpp src/dynamics.cpp src/fusion_stages.cpp
  PUBLIC_DEPS sov_stage sov_common OpenCV::core Eigen3::Eigen
  PRIVATE_DEPS OpenCV::imgproc)
