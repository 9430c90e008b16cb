# Motion-capture renderer: BVH parsing, forward kinematics and a solid human
# figure rendered as grayscale video (training clips for recognizer/).
add_library(vidx_synth
  bvh.cc
  figure_renderer.cc
  mocap_dataset.cc
  procedural_motion.cc
)
target_link_libraries(vidx_synth PUBLIC vidx_core Eigen3::Eigen ${OpenCV_LIBS})

add_executable(vidx_render_dev tools/render_take.cc)
target_link_libraries(vidx_render_dev PRIVATE vidx_synth CLI11::CLI11)

vidx_add_test(synth_test
  SOURCES bvh_test.cc figure_renderer_test.cc mocap_dataset_test.cc procedural_motion_test.cc
  LIBS vidx_synth
  LABELS synth)
