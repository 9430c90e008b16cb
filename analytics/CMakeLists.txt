# Questions asked after indexing: zones, lines, heatmaps, rendered footage and
# the HTML report, all from the stored tracks.
add_library(vidx_analytics zones_file.cc place_geometry.cc place_events.cc place_query.cc pictures.cc render.cc report.cc)
target_link_libraries(vidx_analytics PUBLIC vidx_db vidx_tracker vidx_core ${OpenCV_LIBS}
  PRIVATE nlohmann_json::nlohmann_json)

vidx_add_test(analytics_test SOURCES zones_file_test.cc place_events_test.cc place_query_test.cc pictures_test.cc LIBS vidx_analytics vidx_testing)
