add_library(vidx_indexer camera_groups.cc indexer.cc inputs.cc recognition.cc video_source.cc)
target_link_libraries(vidx_indexer PUBLIC vidx_tracker vidx_recognizer vidx_db vidx_core ${OpenCV_LIBS} nlohmann_json::nlohmann_json Threads::Threads)

vidx_add_test(indexer_test SOURCES inputs_test.cc LIBS vidx_indexer)

# Development tool: the sliding windows of every track of an indexed video.
add_executable(vidx_segment_dev tools/segment_dev.cc)
target_link_libraries(vidx_segment_dev PRIVATE vidx_indexer CLI11::CLI11)
