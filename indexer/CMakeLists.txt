add_library(vidx_indexer camera_groups.cc indexer.cc index_video.cc inputs.cc recognition.cc rescore.cc training_samples.cc video_source.cc)
target_link_libraries(vidx_indexer PUBLIC vidx_tracker vidx_recognizer vidx_datasets vidx_db vidx_core ${OpenCV_LIBS} nlohmann_json::nlohmann_json Threads::Threads)

vidx_add_test(indexer_test SOURCES inputs_test.cc video_source_test.cc LIBS vidx_indexer vidx_testing)
