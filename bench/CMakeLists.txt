# Benchmarks: not tests. Run with `make bench` (see docs/RESULTS.md).
add_executable(bench_index bench_index.cc child_process.cc)
target_link_libraries(bench_index PRIVATE vidx_indexer vidx_db vidx_tracker vidx_testing nlohmann_json::nlohmann_json)
target_compile_definitions(bench_index PRIVATE VIDX_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  VIDX_DEFAULT_MODEL_PATH="${CMAKE_BINARY_DIR}/models/default.vidxmodel"
  VIDX_CLI_PATH="$<TARGET_FILE:vidx>")
add_dependencies(bench_index vidx)

add_executable(bench_search bench_search.cc)
target_link_libraries(bench_search PRIVATE vidx_db)

add_executable(bench_places bench_places.cc)
target_link_libraries(bench_places PRIVATE vidx_analytics)
target_compile_definitions(bench_places PRIVATE VIDX_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_executable(bench_merge bench_merge.cc)
target_link_libraries(bench_merge PRIVATE vidx_db vidx_testing_index)
