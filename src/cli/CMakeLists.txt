# The curvetrace executable: one thin driver per subcommand.
add_executable(curvetrace
  main.cpp
  batch_command.cpp
  diff_command.cpp
  fast_exit.cpp
  frame_sequence.cpp
  huge_pages.cpp
  import_command.cpp
  output_checks.cpp
  plot_basis_command.cpp
  render_command.cpp
  sample_command.cpp
  scene_jobs.cpp
  sheet_command.cpp
)
target_compile_definitions(curvetrace PRIVATE CT_VERSION="${PROJECT_VERSION}")
target_link_libraries(curvetrace PRIVATE ct_render ct_image ct_geometry ct_scene ct_curves
                                         CLI11::CLI11 ct_warnings)
# The binary sits at the top of the build tree: build/curvetrace.
set_target_properties(curvetrace PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# `cmake --install build --prefix P` gives P/bin/curvetrace (and, with CT_IMAGE_MODULE, the
# module in P/lib/curvetrace/, where the executable looks for it: src/image/image_module.h).
install(TARGETS curvetrace RUNTIME DESTINATION bin)
