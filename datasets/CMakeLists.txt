# Reading recognizer training data from disk (Weizmann strips, a user folder
# layout, clips by time range inside a longer video).
add_library(vidx_datasets dataset.cc readers.cc)
target_link_libraries(vidx_datasets PUBLIC vidx_recognizer vidx_synth vidx_eval vidx_core ${OpenCV_LIBS})

vidx_add_test(datasets_test
  SOURCES dataset_test.cc readers_test.cc weizmann_evaluation_test.cc
  LIBS vidx_datasets vidx_testing)

# The recognizer on rendered mocap-bandai.
vidx_add_test(datasets_mocap_test
  SOURCES mocap_evaluation_test.cc
  LIBS vidx_recognizer vidx_synth)
