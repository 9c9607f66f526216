# tests for the render layer
ct_add_gtest(render_tests
  SOURCES
    bsdf_test.cpp
    camera_test.cpp
    colormap_test.cpp
    film_test.cpp
    filter_test.cpp
    frames_cli_test.cpp
    hair_bsdf_test.cpp
    hair_render_test.cpp
    lights_test.cpp
    motion_test.cpp
    render_cli_test.cpp
    render_test.cpp
    render_test_util.cpp
    sampler_test.cpp
    scenes_test.cpp
  LIBS ct_render ct_image ct_geometry ct_scene ct_curves)
# render_cli_test.cpp runs the curvetrace executable.
add_dependencies(render_tests curvetrace)

# Degenerate but valid input (coincident points, cusps, extreme scales, curves through the eye).
ct_add_gtest(degenerate_tests
  SOURCES
    degenerate_test.cpp
    render_test_util.cpp
  LIBS ct_render ct_image ct_geometry ct_scene ct_curves)
