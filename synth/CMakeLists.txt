# Motion-capture renderer: BVH parsing, forward kinematics and a solid human
# figure rendered as grayscale video (training clips for recognizer/).
add_library(vidx_synth
  bvh.cc
  composite_io.cc
  composite_people.cc
  composite_render.cc
  composite_takes.cc
  figure_body.cc
  figure_renderer.cc
  mocap_dataset.cc
  procedural_motion.cc
)
target_link_libraries(vidx_synth PUBLIC vidx_core Eigen3::Eigen ${OpenCV_LIBS}
  PRIVATE nlohmann_json::nlohmann_json)

add_executable(vidx_render_dev tools/render_take.cc)
target_link_libraries(vidx_render_dev PRIVATE vidx_synth CLI11::CLI11)

# Composite evaluation scenes (several people, action sequences) to a folder + contact sheet.
add_executable(vidx_composite_dev tools/composite_scene_dev.cc)
target_link_libraries(vidx_composite_dev PRIVATE vidx_synth CLI11::CLI11)
target_compile_definitions(vidx_composite_dev PRIVATE
  VIDX_DEFAULT_MOCAP_DIR="${VIDX_SHARED_DATA_DIR}/mocap-bandai"
  VIDX_DEFAULT_PLATE_VIDEO="${VIDX_SHARED_DATA_DIR}/pets09-s2l1/vtest.avi")

vidx_add_test(synth_test
  SOURCES bvh_test.cc figure_renderer_test.cc mocap_dataset_test.cc procedural_motion_test.cc
  LIBS vidx_synth vidx_testing
  LABELS synth)

vidx_add_test(synth_composite_test
  SOURCES composite_scene_test.cc
  LIBS vidx_synth
  LABELS synth)
