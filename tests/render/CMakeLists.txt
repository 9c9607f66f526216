# tests for the render layer
ct_add_gtest(render_tests
  SOURCES
    bsdf_test.cpp
    camera_test.cpp
    colormap_test.cpp
    filter_test.cpp
    lights_test.cpp
    render_cli_test.cpp
    render_test.cpp
    render_test_util.cpp
    sampler_test.cpp
    scenes_test.cpp
  LIBS ct_render ct_image ct_geometry ct_scene ct_curves)
# render_cli_test.cpp runs the curvetrace executable.
add_dependencies(render_tests curvetrace)
