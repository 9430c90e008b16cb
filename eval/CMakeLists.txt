# Tracking and recognition metrics computed by vidx itself: MOTChallenge /
# TrackEval CLEAR, identity and HOTA for tracks, temporal-IoU matching for
# action segments, and the readers of their ground truth. Depends on core only.
add_library(vidx_eval mot_metrics.cc mot_text.cc segment_csv.cc segment_metrics.cc segment_pairing.cc)
target_link_libraries(vidx_eval PUBLIC vidx_core)

vidx_add_test(eval_test
  SOURCES mot_metrics_test.cc mot_pets_test.cc segment_csv_test.cc segment_metrics_test.cc segment_pairing_test.cc
  LIBS vidx_eval)
