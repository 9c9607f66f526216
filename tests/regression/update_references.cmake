# Renders every manifest case into REF_DIR/NAME.exr (cmake -P). The only writer of
# reference_images/: run it through scripts/update-references or `cmake --build B
# --target update-references`, never from a test.
# -DEXE=curvetrace -DMANIFEST=... -DSOURCE_DIR=... -DREF_DIR=... [-DONLY=name;name]
cmake_minimum_required(VERSION 3.25)
include("${CMAKE_CURRENT_LIST_DIR}/regression_common.cmake")
ct_regression_read_manifest("${MANIFEST}" m)
file(MAKE_DIRECTORY "${REF_DIR}")
set(names ${m_NAMES})
if(ONLY)
  set(names ${ONLY})
endif()
foreach(name IN LISTS names)
  # All cores: the tests render with the manifest's thread count, so every test run
  # also checks that the image does not depend on it. EXR is half float (the default).
  ct_regression_render_args("${m_JSON}" "${name}" "${SOURCE_DIR}" "${REF_DIR}/${name}.exr" 0 args)
  execute_process(COMMAND "${EXE}" ${args} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "update-references: ${name}: curvetrace exit ${rc}")
  endif()
  message(STATUS "update-references: wrote ${REF_DIR}/${name}.exr")
endforeach()

# Stale references of removed cases, and the size budget (~20 MB).
file(GLOB refs "${REF_DIR}/*.exr")
set(total 0)
foreach(f IN LISTS refs)
  get_filename_component(n "${f}" NAME_WE)
  if(NOT n IN_LIST m_NAMES)
    message(WARNING "update-references: ${f} belongs to no manifest case; delete it")
  endif()
  file(SIZE "${f}" s)
  math(EXPR total "${total} + ${s}")
endforeach()
math(EXPR kib "${total} / 1024")
message(STATUS "update-references: reference_images/ holds ${kib} KiB")
if(total GREATER 20000000)
  message(FATAL_ERROR "update-references: reference_images/ is over 20 MB; lower the manifest resolutions")
endif()
