# The curvetrace executable: one thin driver per subcommand.
add_executable(curvetrace
  main.cpp
  diff_command.cpp
  render_command.cpp
  sample_command.cpp
)
target_compile_definitions(curvetrace PRIVATE CT_VERSION="${PROJECT_VERSION}")
target_link_libraries(curvetrace PRIVATE ct_render ct_image ct_geometry ct_scene ct_curves
                                         CLI11::CLI11 ct_warnings)
