# Shared by the configure step (CMakeLists.txt) and the cmake -P scripts of the
# regression suite, so the tests and scripts/update-references build the very same
# render command line from tests/regression.json.

# Reads the manifest; sets <prefix>_JSON (the text) and <prefix>_NAMES (case names).
function(ct_regression_read_manifest manifest prefix)
  file(READ "${manifest}" json)
  string(JSON count LENGTH "${json}" cases)
  set(names "")
  if(count GREATER 0)
    math(EXPR last "${count} - 1")
    foreach(i RANGE ${last})
      string(JSON name GET "${json}" cases ${i} name)
      list(APPEND names "${name}")
    endforeach()
  endif()
  set(${prefix}_JSON "${json}" PARENT_SCOPE)
  set(${prefix}_NAMES "${names}" PARENT_SCOPE)
endfunction()

# Index of case `name` in the manifest text, or a fatal error.
function(ct_regression_case_index json name outvar)
  string(JSON count LENGTH "${json}" cases)
  math(EXPR last "${count} - 1")
  foreach(i RANGE ${last})
    string(JSON n GET "${json}" cases ${i} name)
    if(n STREQUAL name)
      set(${outvar} ${i} PARENT_SCOPE)
      return()
    endif()
  endforeach()
  message(FATAL_ERROR "regression: no case named '${name}' in the manifest")
endfunction()

# The curvetrace arguments that render case `name` into `output` with `threads`
# worker threads (0 = all cores).
function(ct_regression_render_args json name source_dir output threads outvar)
  ct_regression_case_index("${json}" "${name}" i)
  string(JSON kind GET "${json}" cases ${i} kind)
  string(JSON file GET "${json}" cases ${i} file)
  string(JSON w GET "${json}" cases ${i} resolution 0)
  string(JSON h GET "${json}" cases ${i} resolution 1)
  string(JSON spp GET "${json}" cases ${i} spp)
  if(kind STREQUAL "scene")
    string(JSON seed GET "${json}" cases ${i} seed)
    set(args render "${source_dir}/${file}" -o "${output}" --res ${w}x${h} --spp ${spp}
             --seed ${seed} --threads ${threads} --quiet)
    # Optional scene overrides: "set": ["/film/x=1", ...].
    string(JSON nset ERROR_VARIABLE noset LENGTH "${json}" cases ${i} set)
    if(NOT noset AND nset GREATER 0)
      math(EXPR lastset "${nset} - 1")
      foreach(k RANGE ${lastset})
        string(JSON s GET "${json}" cases ${i} set ${k})
        list(APPEND args --set "${s}")
      endforeach()
    endif()
  elseif(kind STREQUAL "sheet")
    set(args sheet "${source_dir}/${file}" -o "${output}" --cell-size ${w}x${h} --spp ${spp}
             --threads ${threads} --quiet)
  else()
    message(FATAL_ERROR "regression: case '${name}': kind must be 'scene' or 'sheet', got '${kind}'")
  endif()
  set(${outvar} "${args}" PARENT_SCOPE)
endfunction()

# The `curvetrace diff` threshold options of case `name`: each key of its `key`
# object ("diff", or "diff_cross_isa" for a reference of another Embree ISA)
# becomes --key value.
function(ct_regression_diff_args json name key outvar)
  ct_regression_case_index("${json}" "${name}" i)
  string(JSON n LENGTH "${json}" cases ${i} ${key})
  set(args "")
  if(n GREATER 0)
    math(EXPR last "${n} - 1")
    foreach(k RANGE ${last})
      string(JSON option MEMBER "${json}" cases ${i} ${key} ${k})
      string(JSON value GET "${json}" cases ${i} ${key} ${option})
      list(APPEND args --${option} ${value})
    endforeach()
  endif()
  set(${outvar} "${args}" PARENT_SCOPE)
endfunction()
