# Test support shared by the unit and integration tests (not part of vidx).
add_library(vidx_testing temp_dir.cc)
