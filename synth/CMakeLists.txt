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
  procedural_gestures.cc
  procedural_motion.cc
)
target_link_libraries(vidx_synth PUBLIC vidx_core Eigen3::Eigen ${OpenCV_LIBS}
  PRIVATE nlohmann_json::nlohmann_json)

vidx_add_test(synth_test
  SOURCES bvh_test.cc figure_renderer_test.cc mocap_dataset_test.cc procedural_gestures_test.cc procedural_motion_test.cc
  LIBS vidx_synth vidx_testing
  LABELS synth)

vidx_add_test(synth_composite_test
  SOURCES composite_scene_test.cc
  LIBS vidx_synth
  LABELS synth)
