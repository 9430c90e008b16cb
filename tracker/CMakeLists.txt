add_library(vidx_tracker
  tracker_options.cc
  background_model.cc
  background_passes.cc
  gaussian_blur.cc
  blob_extractor.cc
  blob_graph.cc
  camera.cc
  kalman.cc
  scene.cc
  pedestrian_tracker.cc
  pedestrian_relaxation.cc
  pedestrian_appearance.cc
  self_calibration.cc
  camera_check.cc
  tracker.cc)
target_link_libraries(vidx_tracker PUBLIC vidx_core ${OpenCV_LIBS} Eigen3::Eigen
  PRIVATE nlohmann_json::nlohmann_json)

vidx_add_test(tracker_test
  SOURCES
    tracker_options_test.cc
    background_model_test.cc
    background_passes_test.cc
    gaussian_blur_test.cc
    blob_extractor_test.cc
    blob_graph_test.cc
    camera_test.cc
    kalman_test.cc
    scene_test.cc
    pedestrian_tracker_test.cc
    pedestrian_scenes_test.cc
    self_calibration_test.cc
    tracker_test.cc
  LIBS vidx_tracker vidx_test_support)

# PETS 2009 regression (real data; skips when absent). Links the metrics of eval/.
vidx_add_test(tracker_pets_test SOURCES pets_regression_test.cc LIBS vidx_tracker vidx_eval
  LABELS real_data)
# The background passes round floats by adding and subtracting 1.5 x 2^23 and
# must match OpenCV's products bit for bit: no fused multiply-adds of their own.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(background_passes.cc PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
endif()
