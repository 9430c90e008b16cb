# The files annotators and other tools exchange: CVAT for video XML, KW18
# tracks, GeoJSON trajectories, ELAN tiers. Depends on core only; the
# commands in cli/ convert to and from the index.
add_library(vidx_formats annotation.cc cvat_xml.cc elan.cc geojson.cc kw18.cc xml.cc)
target_link_libraries(vidx_formats PUBLIC vidx_core pugixml::pugixml)

vidx_add_test(formats_test SOURCES formats_test.cc cvat_xml_test.cc LIBS vidx_formats)
