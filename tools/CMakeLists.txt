# Developer tools (-DVIDX_BUILD_DEV_TOOLS=ON; not installed, not the user CLI):
# the measurements behind models/README.md and docs/, and the renderings of
# synth/ for a person to look at and for scripts/eval-segments.sh.

# The recognizer's speed (docs/RESULTS.md); accuracy is `vidx eval actions`.
add_executable(vidx_recognizer_dev recognizer_dev.cc)
target_link_libraries(vidx_recognizer_dev PRIVATE vidx_datasets CLI11::CLI11)

# The sliding windows of every track of an indexed video, for tuning the segmenter.
add_executable(vidx_segment_dev segment_dev.cc)
target_link_libraries(vidx_segment_dev PRIVATE vidx_indexer CLI11::CLI11)

# Measurements of the default model for models/README.md (held-out procedural and rendered mocap clips).
add_executable(vidx_default_model_dev default_model_dev.cc)
target_link_libraries(vidx_default_model_dev PRIVATE vidx_models CLI11::CLI11)
target_compile_definitions(vidx_default_model_dev PRIVATE
  VIDX_DEFAULT_MODEL_PATH="${CMAKE_BINARY_DIR}/models/default.vidxmodel"
  VIDX_DEFAULT_MOCAP_DIR="${VIDX_SHARED_DATA_DIR}/mocap-bandai")

# Motion capture or a procedural action rendered to video and a contact sheet.
add_executable(vidx_render_dev render_dev.cc)
target_link_libraries(vidx_render_dev PRIVATE vidx_synth CLI11::CLI11)

# Composite evaluation scenes (several people, action sequences) to folders + contact sheets.
add_executable(vidx_composite_dev composite_scene_dev.cc)
target_link_libraries(vidx_composite_dev PRIVATE vidx_synth CLI11::CLI11)
target_compile_definitions(vidx_composite_dev PRIVATE
  VIDX_DEFAULT_MOCAP_DIR="${VIDX_SHARED_DATA_DIR}/mocap-bandai"
  VIDX_DEFAULT_PLATE_VIDEO="${VIDX_SHARED_DATA_DIR}/pets09-s2l1/vtest.avi")
