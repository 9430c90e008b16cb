# Fuzz target bodies, shared by the libFuzzer mains and the corpus replay test.
add_library(vidx_fuzz_targets STATIC targets.cc format_targets.cc)
target_link_libraries(vidx_fuzz_targets PUBLIC vidx_analytics vidx_tracker vidx_recognizer vidx_synth vidx_eval vidx_datasets vidx_formats vidx_cli vidx_testing
                      ${OpenCV_LIBS})

# Every file of every fuzz/corpus/<target>/ through its target: a crash kept
# there fails the normal build's tests.
vidx_add_test(vidx_fuzz_corpus_replay_test SOURCES corpus_replay_test.cc LIBS vidx_fuzz_targets)

# libFuzzer mains, one per parser (-DVIDX_FUZZ=ON, clang only; see fuzz/README.md).
if(VIDX_FUZZ)
  set(VIDX_FUZZ_TARGETS camera_xml camera_json scene_json action_model bvh mot_text segment_csv annotated
      eval_segment_csv zones_geojson cvat_xml kw18 geojson elan config)
  foreach(target IN LISTS VIDX_FUZZ_TARGETS)
    add_executable(fuzz_${target} fuzz_${target}.cc)
    target_link_libraries(fuzz_${target} PRIVATE vidx_fuzz_targets)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()
