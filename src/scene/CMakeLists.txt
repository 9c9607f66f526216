# JSON -> SceneDesc. The only layer that sees JSON.
add_library(ct_scene STATIC
  scene_desc.cpp
)
target_include_directories(ct_scene PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(ct_scene PUBLIC ct_curves PRIVATE nlohmann_json::nlohmann_json ct_warnings)
