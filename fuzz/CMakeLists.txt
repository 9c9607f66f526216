# Fuzz targets. Each target is one file defining
#   extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);
# and is built in one of two ways:
# - CT_FUZZ=ON (clang, build-fuzz, scripts/fuzz): fuzz_<name>, a libFuzzer binary.
# - otherwise (the regular g++ build, also the ASan one): fuzz_<name>_replay, the same
#   entry point behind replay_main.cpp, and a CTest test fuzz_replay_<name> that feeds
#   it every file of its seed folders and of fuzz/regressions/<name>/.
#
# Adding a target (e.g. for an importer):
#   ct_add_fuzzer(hair SOURCES hair_fuzzer.cpp LIBS ct_scene
#                 SEEDS ${PROJECT_SOURCE_DIR}/fuzz/seeds/hair MAX_LEN 65536 [DICT file])
# and create fuzz/regressions/hair/. scripts/fuzz runs every target this file defines
# (FUZZ_TARGETS selects some). SEEDS are also what scripts/fuzz starts the corpus from;
# fuzz/regressions/<name>/ is always added (crashers found by scripts/fuzz land there).
# MAX_LEN (default 16384) and DICT become libFuzzer flags in build-fuzz/fuzz/<name>.flags.

# Scene-format keys and JSON tokens for the JSON targets.
set(json_dict ${CMAKE_CURRENT_SOURCE_DIR}/json.dict)

function(ct_add_fuzzer name)
  cmake_parse_arguments(ARG "" "MAX_LEN;DICT" "SOURCES;LIBS;SEEDS" ${ARGN})
  if(NOT ARG_MAX_LEN)
    set(ARG_MAX_LEN 16384)
  endif()
  set(seeds ${ARG_SEEDS} ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
  if(CT_FUZZ)
    set(exe fuzz_${name})
    add_executable(${exe} ${ARG_SOURCES})
    target_link_options(${exe} PRIVATE -fsanitize=fuzzer)
  else()
    set(exe fuzz_${name}_replay)
    add_executable(${exe} ${ARG_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/replay_main.cpp)
    add_test(NAME fuzz_replay_${name} COMMAND ${exe} ${seeds})
    set_tests_properties(fuzz_replay_${name} PROPERTIES LABELS fuzz TIMEOUT 300)
  endif()
  target_include_directories(${exe} PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${exe} PRIVATE CT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(${exe} PRIVATE ${ARG_LIBS} ct_warnings)
  set_target_properties(${exe} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
  # scripts/fuzz reads these: the seed folders and the libFuzzer flags of each target.
  string(REPLACE ";" "\n" seed_lines "${seeds}")
  file(WRITE ${PROJECT_BINARY_DIR}/fuzz/${name}.seeds "${seed_lines}\n")
  set(flags "-max_len=${ARG_MAX_LEN}")
  if(ARG_DICT)
    string(APPEND flags "\n-dict=${ARG_DICT}")
  endif()
  file(WRITE ${PROJECT_BINARY_DIR}/fuzz/${name}.flags "${flags}\n")
endfunction()

set(bad_inputs ${PROJECT_SOURCE_DIR}/tests/bad_inputs)

# (a) scene text -> SceneDesc -> every curve evaluated, converted to cubic Beziers and
#     lowered to the backend buffers; `sample` reads its curves through the same parser.
ct_add_fuzzer(scene SOURCES scene_fuzzer.cpp LIBS ct_geometry ct_scene ct_curves nlohmann_json::nlohmann_json
              SEEDS ${PROJECT_SOURCE_DIR}/scenes ${CMAKE_CURRENT_SOURCE_DIR}/seeds/scene ${bad_inputs}
              DICT ${json_dict})
# (b) sheet text -> SheetDesc (every cell's patched scene).
ct_add_fuzzer(sheet SOURCES sheet_fuzzer.cpp LIBS ct_scene ct_curves
              SEEDS ${PROJECT_SOURCE_DIR}/scenes/sheets ${CMAKE_CURRENT_SOURCE_DIR}/seeds/sheet ${bad_inputs}
              DICT ${json_dict})
# (c) image file bytes -> readImage -> diffImages, as `curvetrace diff` does.
ct_add_fuzzer(image SOURCES image_fuzzer.cpp LIBS ct_image ct_curves
              SEEDS ${CMAKE_CURRENT_SOURCE_DIR}/seeds/image ${bad_inputs} MAX_LEN 8192)
# (d) HAIR bytes -> parseHair -> hairToCurves -> curves built and lowered, import scene JSON re-parsed.
ct_add_fuzzer(hair_import SOURCES hair_import_fuzzer.cpp LIBS ct_geometry ct_scene ct_curves
              SEEDS ${CMAKE_CURRENT_SOURCE_DIR}/seeds/hair ${bad_inputs})
# (e) pbrt text -> parsePbrt (no Include) -> curves built and lowered, import scene JSON re-parsed.
ct_add_fuzzer(pbrt_import SOURCES pbrt_import_fuzzer.cpp LIBS ct_geometry ct_scene ct_curves
              SEEDS ${CMAKE_CURRENT_SOURCE_DIR}/seeds/pbrt ${bad_inputs})
