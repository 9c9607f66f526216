# JSON -> SceneDesc. The only layer that sees JSON; nlohmann/json.hpp stays in
# the .cpp files and the internal headers json_document.h, json_reader.h and
# curve_parser.h, which no other layer includes.
add_library(ct_scene STATIC
  basis_plot.cpp
  batch_manifest.cpp
  batch_shard.cpp
  curve_file_parser.cpp
  curve_parser.cpp
  curve_sanity.cpp
  file_text.cpp
  hair_file.cpp
  hair_import.cpp
  import_scene.cpp
  imported_curves.cpp
  json_document.cpp
  json_reader.cpp
  motion_parser.cpp
  obj_reader.cpp
  pbrt_file.cpp
  scene_desc.cpp
  scene_parser.cpp
  scene_time.cpp
  sheet_parser.cpp
  suggest.cpp
)
target_include_directories(ct_scene PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(ct_scene PUBLIC ct_curves PRIVATE nlohmann_json::nlohmann_json TBB::tbb ct_warnings)
