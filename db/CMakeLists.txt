add_library(vidx_db sqlite.cc schema.cc index_db.cc index_db_store.cc index_db_query.cc index_db_training.cc
  track_paths.cc merge.cc)
target_link_libraries(vidx_db PUBLIC vidx_core SQLite::SQLite3 PRIVATE nlohmann_json::nlohmann_json)

vidx_add_test(db_test SOURCES index_db_test.cc LIBS vidx_db vidx_testing)
vidx_add_test(merge_test SOURCES merge_test.cc LIBS vidx_db vidx_testing vidx_testing_index)
