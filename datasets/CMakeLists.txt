# Reading recognizer training data from disk (Weizmann strips, a user folder
# layout, clips by time range inside a longer video).
add_library(vidx_datasets readers.cc)
target_link_libraries(vidx_datasets PUBLIC vidx_recognizer vidx_eval vidx_core ${OpenCV_LIBS})

vidx_add_test(datasets_test
  SOURCES readers_test.cc weizmann_evaluation_test.cc
  LIBS vidx_datasets vidx_testing)

# Developer tool: evaluations, sweeps and speed (not the user CLI).
add_executable(vidx_recognizer_dev tools/recognizer_dev.cc)
target_link_libraries(vidx_recognizer_dev PRIVATE vidx_datasets CLI11::CLI11)

# Developer tool: the recognizer on mocap-bandai rendered by synth/.
if(TARGET vidx_synth)
  add_executable(vidx_mocap_eval_dev tools/mocap_eval_dev.cc)
  target_link_libraries(vidx_mocap_eval_dev PRIVATE vidx_recognizer vidx_synth CLI11::CLI11)
endif()

# The recognizer on rendered mocap-bandai (links synth/: a cross-folder test).
if(TARGET vidx_synth)
  vidx_add_test(datasets_mocap_test
    SOURCES mocap_evaluation_test.cc
    LIBS vidx_recognizer vidx_synth)
endif()
