# One regression case (cmake -P): render NAME small, diff it against its reference.
# -DEXE=curvetrace -DREPORT_TOOL=ct_regression_report -DMANIFEST=tests/regression.json
# -DSOURCE_DIR=... -DREF_DIR=... -DOUT_DIR=... -DNAME=...
cmake_minimum_required(VERSION 3.25)
include("${CMAKE_CURRENT_LIST_DIR}/regression_common.cmake")
ct_regression_read_manifest("${MANIFEST}" m)
string(JSON threads GET "${m_JSON}" threads)

file(MAKE_DIRECTORY "${OUT_DIR}")
set(out "${OUT_DIR}/${NAME}.exr")
set(ref "${REF_DIR}/${NAME}.exr")
file(REMOVE "${out}" "${OUT_DIR}/${NAME}.json" "${OUT_DIR}/${NAME}.diff.png" "${OUT_DIR}/${NAME}.diff.txt"
     "${OUT_DIR}/${NAME}.status")

if(NOT EXISTS "${ref}")
  file(WRITE "${OUT_DIR}/${NAME}.status" "no reference image ${ref}")
  message(FATAL_ERROR "regression ${NAME}: no reference ${ref}; run scripts/update-references")
endif()

# The reference and the new image name the Embree ISA that rendered them.
function(ct_read_isa image var)
  execute_process(COMMAND "${REPORT_TOOL}" --attribute "${image}" curvetrace:embree_isa
                  OUTPUT_VARIABLE isa OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "regression ${NAME}: cannot read the metadata of ${image}")
  endif()
  set(${var} "${isa}" PARENT_SCOPE)
endfunction()
ct_read_isa("${ref}" isa_ref)

# -DOTHER_ISA=ON: render with a narrower Embree ISA than the reference's, so that this
# machine checks the case's cross-ISA thresholds as another CPU would meet them.
if(OTHER_ISA)
  if(isa_ref MATCHES "^SSE")
    message(STATUS "regression ${NAME}: SKIPPED, the reference is of Embree ${isa_ref} already")
    return()
  elseif(isa_ref STREQUAL "AVX512")
    set(ENV{CURVETRACE_EMBREE_CONFIG} "isa=avx2")
  else()
    set(ENV{CURVETRACE_EMBREE_CONFIG} "isa=sse4.2")
  endif()
endif()

ct_regression_render_args("${m_JSON}" "${NAME}" "${SOURCE_DIR}" "${out}" ${threads} render_args)
execute_process(COMMAND "${EXE}" ${render_args} RESULT_VARIABLE rc OUTPUT_VARIABLE so ERROR_VARIABLE se)
if(NOT rc EQUAL 0)
  file(WRITE "${OUT_DIR}/${NAME}.status" "render failed (exit ${rc}): ${se}")
  message(FATAL_ERROR "regression ${NAME}: render failed (exit ${rc}):\n${so}${se}")
endif()

ct_read_isa("${out}" isa_out)
if(OTHER_ISA AND isa_ref STREQUAL isa_out)
  message(FATAL_ERROR "regression ${NAME}: CURVETRACE_EMBREE_CONFIG=$ENV{CURVETRACE_EMBREE_CONFIG} left the "
                      "render on Embree ${isa_out}, the reference's ISA")
endif()
if(isa_ref STREQUAL isa_out)
  set(key diff)
else()
  set(key diff_cross_isa)
  message(STATUS "regression ${NAME}: reference rendered with Embree ${isa_ref}, this run with ${isa_out}: "
                 "using the cross-ISA thresholds")
endif()
ct_regression_diff_args("${m_JSON}" "${NAME}" ${key} diff_args)
execute_process(COMMAND "${EXE}" diff "${ref}" "${out}" ${diff_args}
                        -o "${OUT_DIR}/${NAME}.diff.png" --json "${OUT_DIR}/${NAME}.json"
                RESULT_VARIABLE rc OUTPUT_VARIABLE so ERROR_VARIABLE se)
file(WRITE "${OUT_DIR}/${NAME}.diff.txt" "${so}${se}")
message("${so}${se}")
if(rc EQUAL 0)
  message(STATUS "regression ${NAME}: PASS")
elseif(rc EQUAL 1)
  # Within the failure tolerance (e.g. another CPU's SIMD path); shown in the report.
  message(STATUS "regression ${NAME}: WARNING (within tolerance, see report.html)")
else()
  get_filename_component(report_dir "${OUT_DIR}" DIRECTORY)
  message(FATAL_ERROR "regression ${NAME}: curvetrace diff exit ${rc}; see ${report_dir}/report.html")
endif()
