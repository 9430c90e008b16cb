add_subdirectory(support)

add_library(vidx_cli_runner cli_runner.cc synthetic_index.cc)
target_link_libraries(vidx_cli_runner PUBLIC vidx_cli vidx_testing vidx_test_support)
target_compile_definitions(vidx_cli_runner PRIVATE
  VIDX_SHARED_DATA_DIR="${VIDX_SHARED_DATA_DIR}" VIDX_BINARY_DIR="${CMAKE_BINARY_DIR}")

vidx_add_test(index_integration_test SOURCES index_integration_test.cc
  LIBS vidx_cli_runner vidx_test_support nlohmann_json::nlohmann_json)

vidx_add_test(interrupt_test SOURCES interrupt_test.cc
  LIBS vidx_cli_runner vidx_test_support vidx_db nlohmann_json::nlohmann_json)

vidx_add_test(search_cli_test SOURCES search_cli_test.cc
  LIBS vidx_cli_runner vidx_db nlohmann_json::nlohmann_json)

vidx_add_test(actions_cli_test SOURCES actions_cli_test.cc
  LIBS vidx_cli_runner vidx_db nlohmann_json::nlohmann_json ${OpenCV_LIBS})

vidx_add_test(clip_cli_test SOURCES clip_cli_test.cc
  LIBS vidx_cli_runner vidx_test_support vidx_db nlohmann_json::nlohmann_json ${OpenCV_LIBS})

# Composite scenes (rendered from mocap-bandai over the vtest plate): segment F1 regression.
vidx_add_test(composite_segments_test SOURCES composite_segments_test.cc
  LIBS vidx_cli_runner vidx_synth vidx_db nlohmann_json::nlohmann_json ${OpenCV_LIBS}
  LABELS real_data)

# The training-set loop end to end: index, search, correct, retrain, rescore, found.
vidx_add_test(training_loop_test SOURCES training_loop_test.cc
  LIBS vidx_cli_runner vidx_synth vidx_db nlohmann_json::nlohmann_json
  LABELS real_data)

vidx_add_test(rescore_cli_test SOURCES rescore_cli_test.cc
  LIBS vidx_cli_runner vidx_test_support vidx_db nlohmann_json::nlohmann_json)

# Hostile input: output safety, limits, refusals, signals, read-only indexes.
vidx_add_test(hostile_input_test SOURCES hostile_input_test.cc
  LIBS vidx_cli_runner vidx_test_support vidx_db nlohmann_json::nlohmann_json)

# After indexing: zones, lines, heatmap, render and the HTML report (opened in headless chromium).
vidx_add_test(places_cli_test SOURCES places_cli_test.cc
    LIBS vidx_cli_runner vidx_test_support vidx_db nlohmann_json::nlohmann_json ${OpenCV_LIBS})

# Annotation formats (CVAT XML, KW18, GeoJSON, ELAN) and --config files through the commands.
vidx_add_test(formats_cli_test SOURCES formats_cli_test.cc
  LIBS vidx_cli_runner vidx_test_support vidx_db nlohmann_json::nlohmann_json ${OpenCV_LIBS})

# The cluster recipes of samples/cluster run here: GNU parallel (4 local
# shards) and a single-node Slurm (skips with the reason where it cannot start).
vidx_add_test(cluster_test SOURCES cluster_test.cc
  LIBS vidx_cli_runner vidx_test_support vidx_testing_index nlohmann_json::nlohmann_json)

# The Kubernetes Indexed Job manifest's structure (it is not run on a cluster here).
if(VIDX_BUILD_TESTS)
  add_test(NAME k8s_job_manifest
    COMMAND python3 ${CMAKE_SOURCE_DIR}/tests/cluster/check_job_manifest.py
      ${CMAKE_SOURCE_DIR}/samples/cluster/vidx-job.yaml ${CMAKE_SOURCE_DIR}/samples/cluster/Containerfile)
endif()

# A merge killed with SIGKILL, then run again: the index is intact, nothing lost or doubled.
vidx_add_test(merge_kill_test SOURCES merge_kill_test.cc
  LIBS vidx_cli_runner vidx_db vidx_testing_index)
