# Action recognizer, thesis chapter 4: pure algorithms, no file or terminal I/O.
add_library(vidx_recognizer
  action_model.cc
  classifier.cc
  eigenspace.cc
  evaluation.cc
  feature_image.cc
  manifold_distance.cc
  normalization.cc
  person_locator.cc
  recognizer.cc
  recognizer_options.cc
  segmenter_options.cc
  sweep_plot.cc
  track_kinematics.cc
  track_segmenter.cc
  window_classifier.cc
  window_segments.cc)
target_link_libraries(vidx_recognizer PUBLIC vidx_core ${OpenCV_LIBS} Eigen3::Eigen)

vidx_add_test(recognizer_test
  SOURCES
    action_model_test.cc
    classifier_test.cc
    eigenspace_test.cc
    feature_image_test.cc
    manifold_distance_test.cc
    normalization_test.cc
    person_locator_test.cc
    recognizer_test.cc
    track_kinematics_test.cc
    track_segmenter_test.cc
    window_segments_test.cc
  LIBS vidx_recognizer)
