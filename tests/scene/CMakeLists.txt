# tests for the scene layer
ct_add_gtest(scene_tests
  SOURCES
    curve_parser_test.cpp
    example_scenes_test.cpp
    file_text_test.cpp
    hair_material_test.cpp
    json_document_test.cpp
    motion_parser_test.cpp
    obj_reader_test.cpp
    overrides_test.cpp
    scene_errors_test.cpp
    scene_parser_test.cpp
    suggest_test.cpp
  LIBS ct_scene nlohmann_json::nlohmann_json)

# HAIR and pbrt importers (own binary: built and run without the rest of the scene tests)
ct_add_gtest(import_tests
  SOURCES
    hair_file_test.cpp
    pbrt_import_test.cpp
  LIBS ct_scene)
