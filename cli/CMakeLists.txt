add_library(vidx_cli cli.cc output.cc progress.cc track_query.cc
  cmd_index.cc cmd_videos.cc cmd_tracks.cc cmd_export.cc cmd_eval.cc cmd_search.cc cmd_count.cc cmd_plot.cc cmd_actions.cc cmd_samples.cc cmd_clip.cc
  cmd_rescore.cc cmd_calibrate.cc cmd_merge.cc model_spec.cc)
target_link_libraries(vidx_cli PUBLIC vidx_indexer vidx_db vidx_eval vidx_datasets vidx_synth vidx_core CLI11::CLI11 nlohmann_json::nlohmann_json)

add_executable(vidx main.cc)
target_link_libraries(vidx PRIVATE vidx_cli)

vidx_add_test(cli_test SOURCES output_test.cc progress_test.cc LIBS vidx_cli)
