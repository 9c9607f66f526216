# One GoogleTest binary per layer; each file is <unit>_test.cpp.
function(ct_add_gtest name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main ct_warnings)
  # tests/support/: helpers shared by the suites (#include "support/...").
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE
    CT_SOURCE_DIR="${PROJECT_SOURCE_DIR}" CT_BINARY_DIR="${PROJECT_BINARY_DIR}"
    CT_CURVETRACE_EXE="$<TARGET_FILE:curvetrace>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${name})
endfunction()

add_subdirectory(curves)
add_subdirectory(scene)
add_subdirectory(geometry)
add_subdirectory(render)
add_subdirectory(image)
add_subdirectory(cli)
add_subdirectory(sheets)
add_subdirectory(regression)
