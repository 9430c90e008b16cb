add_library(vidx_tracker
  tracker_options.cc
  background_model.cc
  blob_extractor.cc
  blob_graph.cc
  tracker.cc)
target_link_libraries(vidx_tracker PUBLIC vidx_core ${OpenCV_LIBS} Eigen3::Eigen)

# Development tool: decodes a video, tracks it, writes MOT text (and metrics when
# the eval library is available).
add_executable(vidx_track_dev tools/track_video.cc)
target_link_libraries(vidx_track_dev PRIVATE vidx_tracker)
# eval/ is configured after tracker/, so its target is tested at generate time.
if(EXISTS "${CMAKE_SOURCE_DIR}/eval/mot_metrics.h")
  target_link_libraries(vidx_track_dev PRIVATE $<$<TARGET_EXISTS:vidx_eval>:vidx_eval>)
  target_compile_definitions(vidx_track_dev PRIVATE
    $<$<TARGET_EXISTS:vidx_eval>:VIDX_TRACK_DEV_HAS_EVAL=1>)
endif()

vidx_add_test(tracker_test
  SOURCES
    tracker_options_test.cc
    background_model_test.cc
    blob_extractor_test.cc
    blob_graph_test.cc
    tracker_test.cc
  LIBS vidx_tracker vidx_test_support)
