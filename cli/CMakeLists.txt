add_library(vidx_cli cli.cc output.cc progress.cc track_query.cc model_spec.cc dataset_flags.cc annotation_io.cc
  config_file.cc cmd_index.cc cmd_videos.cc cmd_tracks.cc cmd_export.cc cmd_eval.cc cmd_search.cc cmd_labels.cc
  cmd_count.cc cmd_plot.cc cmd_train.cc cmd_classify.cc cmd_eval_actions.cc cmd_samples.cc cmd_clip.cc cmd_rescore.cc
  cmd_review.cc cmd_models.cc cmd_calibrate.cc cmd_merge.cc cmd_places.cc cmd_heatmap.cc cmd_render.cc cmd_report.cc)
target_link_libraries(vidx_cli PUBLIC vidx_analytics vidx_indexer vidx_db vidx_eval vidx_formats vidx_datasets vidx_synth vidx_core CLI11::CLI11 nlohmann_json::nlohmann_json)

add_executable(vidx main.cc)
target_link_libraries(vidx PRIVATE vidx_cli)

vidx_add_test(cli_test SOURCES output_test.cc progress_test.cc LIBS vidx_cli)
