# Comparison sheets, basis plots and batch rendering.

# Library level: sheet parsing and patches, basis plots, layout and text, shards, manifest.
ct_add_gtest(sheets_tests
  SOURCES
    basis_plot_test.cpp
    batch_shard_test.cpp
    image_hash_test.cpp
    sheet_layout_test.cpp
    sheet_parser_test.cpp
  LIBS ct_scene ct_image)

# End to end through the built curvetrace: sheet, plot-basis and batch.
ct_add_gtest(sheets_cli_tests
  SOURCES
    batch_cli_test.cpp
    sheet_cli_test.cpp
  LIBS ct_scene ct_image)
add_dependencies(sheets_cli_tests curvetrace)

# Opt-in (CURVETRACE_SLURM_TEST=1): a single-node Slurm on localhost runs the batch as a
# job array; the results must equal a local batch. Skipped (exit 77) otherwise.
add_test(NAME slurm_batch_test
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm_batch_test.sh $<TARGET_FILE:curvetrace> ${PROJECT_SOURCE_DIR})
set_tests_properties(slurm_batch_test PROPERTIES SKIP_RETURN_CODE 77 LABELS slurm TIMEOUT 600)
