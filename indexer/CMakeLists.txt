add_library(vidx_indexer indexer.cc inputs.cc video_source.cc)
target_link_libraries(vidx_indexer PUBLIC vidx_tracker vidx_db vidx_core ${OpenCV_LIBS} nlohmann_json::nlohmann_json Threads::Threads)

vidx_add_test(indexer_test SOURCES inputs_test.cc LIBS vidx_indexer)
