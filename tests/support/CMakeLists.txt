# Shared test support (owned by the tracker helper): synthetic scenes with exact
# ground truth, used by tracker tests and the integration tests.
add_library(vidx_test_support synthetic_scene.cc truth_track.cc)
target_link_libraries(vidx_test_support PUBLIC vidx_core ${OpenCV_LIBS})

vidx_add_test(test_support_test SOURCES synthetic_scene_test.cc LIBS vidx_test_support vidx_testing)
