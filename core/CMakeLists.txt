add_library(vidx_core status.cc strings.cc types.cc linear_assignment.cc limits.cc files.cc json.cc crc32.cc fnv1a.cc track_path.cc)
target_link_libraries(vidx_core PUBLIC Threads::Threads nlohmann_json::nlohmann_json)

vidx_add_test(core_test SOURCES status_test.cc strings_test.cc types_test.cc limits_test.cc files_test.cc json_test.cc
  crc32_test.cc fnv1a_test.cc track_path_test.cc options_test.cc LIBS vidx_core)
vidx_add_test(core_linear_assignment_test SOURCES linear_assignment_test.cc LIBS vidx_core)
