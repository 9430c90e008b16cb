# vidx's default action model (walk / run), made at build time from procedural
# motion rendered by synth/ (models/README.md).
add_library(vidx_models default_model.cc)
target_link_libraries(vidx_models PUBLIC vidx_synth vidx_recognizer vidx_core
  PRIVATE nlohmann_json::nlohmann_json)

add_executable(vidx_make_default_model make_default_model.cc)
target_link_libraries(vidx_make_default_model PRIVATE vidx_models CLI11::CLI11)

# The CLI looks for <dir of the vidx binary>/../models/default.vidxmodel
# (build/cli/vidx -> build/models/default.vidxmodel): keep this path.
set(VIDX_DEFAULT_MODEL ${CMAKE_BINARY_DIR}/models/default.vidxmodel)
set(VIDX_DEFAULT_MODEL_PROVENANCE ${CMAKE_BINARY_DIR}/models/default.provenance.json)
add_custom_command(
  OUTPUT ${VIDX_DEFAULT_MODEL} ${VIDX_DEFAULT_MODEL_PROVENANCE}
  COMMAND vidx_make_default_model --out ${VIDX_DEFAULT_MODEL} --provenance ${VIDX_DEFAULT_MODEL_PROVENANCE}
  DEPENDS vidx_make_default_model
  COMMENT "Making the default action model (procedural walk/run renderings)"
  VERBATIM)
add_custom_target(vidx_default_model ALL DEPENDS ${VIDX_DEFAULT_MODEL} ${VIDX_DEFAULT_MODEL_PROVENANCE})

vidx_add_test(models_test
  SOURCES default_model_test.cc
  LIBS vidx_models nlohmann_json::nlohmann_json
  LABELS models)
if(VIDX_BUILD_TESTS)
  add_dependencies(models_test vidx_default_model)
  target_compile_definitions(models_test PRIVATE VIDX_DEFAULT_MODEL_PATH="${VIDX_DEFAULT_MODEL}")
endif()
