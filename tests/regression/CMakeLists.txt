# The image regression suite (issue 4): one CTest test per case of
# tests/regression.json, a manifest-coverage test, the HTML report, a headless
# Chromium check of the report, and tests that the thresholds catch real changes.
# Outputs go to <build>/regression/. References change only through
# scripts/update-references or the update-references target.
include(${CMAKE_CURRENT_SOURCE_DIR}/regression_common.cmake)

set(CT_REGRESSION_MANIFEST ${PROJECT_SOURCE_DIR}/tests/regression.json)
set(CT_REGRESSION_REFS ${PROJECT_SOURCE_DIR}/reference_images)
set(CT_REGRESSION_OUT ${PROJECT_BINARY_DIR}/regression)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CT_REGRESSION_MANIFEST})
ct_regression_read_manifest(${CT_REGRESSION_MANIFEST} ct_manifest)

set(ct_script_args
  -DEXE=$<TARGET_FILE:curvetrace> -DREPORT_TOOL=$<TARGET_FILE:ct_regression_report> -DMANIFEST=${CT_REGRESSION_MANIFEST} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
  -DREF_DIR=${CT_REGRESSION_REFS} -DOUT_DIR=${CT_REGRESSION_OUT})

# The only way references change.
add_custom_target(update-references
  COMMAND ${CMAKE_COMMAND} ${ct_script_args} -P ${CMAKE_CURRENT_SOURCE_DIR}/update_references.cmake
  DEPENDS curvetrace USES_TERMINAL
  COMMENT "Rendering every regression case into reference_images/")

add_executable(ct_regression_report regression_report.cpp report_html.cpp)
target_link_libraries(ct_regression_report PRIVATE ct_image nlohmann_json::nlohmann_json ct_warnings)

add_test(NAME regression.manifest_covers_scenes
  COMMAND ${CMAKE_COMMAND} ${ct_script_args} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_manifest.cmake)
set_tests_properties(regression.manifest_covers_scenes PROPERTIES LABELS regression)

# Clears outputs of earlier runs so the report shows this run only.
add_test(NAME regression.prepare
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${CT_REGRESSION_OUT}/cases)
set_tests_properties(regression.prepare PROPERTIES FIXTURES_SETUP ct_regression_run LABELS regression)

foreach(name IN LISTS ct_manifest_NAMES)
  add_test(NAME regression.${name}
    COMMAND ${CMAKE_COMMAND} ${ct_script_args} -DOUT_DIR=${CT_REGRESSION_OUT}/cases -DNAME=${name}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/run_case.cmake)
  set_tests_properties(regression.${name} PROPERTIES
    FIXTURES_REQUIRED ct_regression_run LABELS regression TIMEOUT 120)
endforeach()

# Each case again, rendered with a narrower Embree ISA than its reference's (AVX2 against an
# AVX-512 reference, else SSE4.2) and held to its diff_cross_isa thresholds: what another CPU
# would meet, checked on this one. Not in sanitizer builds: the ISA paths are Embree's, which
# the sanitizers do not instrument, and the main stage runs them.
if(NOT CT_SANITIZE)
  foreach(name IN LISTS ct_manifest_NAMES)
    add_test(NAME regression.cross_isa.${name}
      COMMAND ${CMAKE_COMMAND} ${ct_script_args} -DOUT_DIR=${CT_REGRESSION_OUT}/cross_isa -DNAME=${name}
              -DOTHER_ISA=ON -P ${CMAKE_CURRENT_SOURCE_DIR}/run_case.cmake)
    set_tests_properties(regression.cross_isa.${name} PROPERTIES
      LABELS regression TIMEOUT 120 SKIP_REGULAR_EXPRESSION "regression [a-z_0-9]+: SKIPPED")
  endforeach()
endif()

# Runs after every case (passed or failed): report.html + summary.json.
add_test(NAME regression.report
  COMMAND ct_regression_report --out ${CT_REGRESSION_OUT} --cases ${CT_REGRESSION_OUT}/cases
          --refs ${CT_REGRESSION_REFS} ${ct_manifest_NAMES})
set_tests_properties(regression.report PROPERTIES
  FIXTURES_CLEANUP ct_regression_run FIXTURES_SETUP ct_regression_report LABELS regression)

# Opens the report in headless Chromium: images load, toggles and sliders work;
# saves report.png beside it. Skipped (77) when chromium is not installed.
find_program(CT_CHROMIUM NAMES chromium chromium-browser)
add_test(NAME regression.report_in_chromium
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_report_chromium.sh "${CT_CHROMIUM}" ${CT_REGRESSION_OUT}/report.html)
set_tests_properties(regression.report_in_chromium PROPERTIES
  FIXTURES_REQUIRED ct_regression_report LABELS regression SKIP_RETURN_CODE 77 TIMEOUT 120)

# The thresholds catch what they must (modified copies of the references, a curve
# moved by one pixel) and thread count / tile size change nothing.
set(ct_case_table "")
foreach(name IN LISTS ct_manifest_NAMES)
  ct_regression_diff_args("${ct_manifest_JSON}" ${name} diff d)
  list(JOIN d "\", \"" dq)
  ct_regression_diff_args("${ct_manifest_JSON}" ${name} diff_cross_isa x)
  list(JOIN x "\", \"" xq)
  ct_regression_case_index("${ct_manifest_JSON}" ${name} i)
  string(JSON file GET "${ct_manifest_JSON}" cases ${i} file)
  string(JSON w GET "${ct_manifest_JSON}" cases ${i} resolution 0)
  string(JSON h GET "${ct_manifest_JSON}" cases ${i} resolution 1)
  string(JSON spp GET "${ct_manifest_JSON}" cases ${i} spp)
  string(JSON seed ERROR_VARIABLE noseed GET "${ct_manifest_JSON}" cases ${i} seed)
  if(noseed)
    set(seed 0)
  endif()
  string(APPEND ct_case_table "  {\"${name}\", \"${file}\", ${w}, ${h}, ${spp}, ${seed}, {\"${dq}\"}, {\"${xq}\"}},\n")
endforeach()
configure_file(regression_cases.h.in ${CMAKE_CURRENT_BINARY_DIR}/regression_cases.h @ONLY)
ct_add_gtest(regression_catch_test
  SOURCES regression_catch_test.cpp
  LIBS ct_render ct_geometry ct_scene ct_image ct_curves)
target_include_directories(regression_catch_test PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_compile_definitions(regression_catch_test PRIVATE
  CT_REGRESSION_REFS="${CT_REGRESSION_REFS}" CT_REGRESSION_OUT="${CT_REGRESSION_OUT}")
