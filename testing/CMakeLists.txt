# Test support shared by the unit and integration tests (not part of vidx).
add_library(vidx_testing temp_dir.cc)

# Comparing two indexes by content (merge and cluster tests).
add_library(vidx_testing_index index_content.cc)
target_link_libraries(vidx_testing_index PUBLIC vidx_db)
