# Camera, sampler, materials, lights, integrators, film and the tiled renderer.
add_library(ct_render STATIC
  render_placeholder.cpp
)
target_include_directories(ct_render PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(ct_render PUBLIC ct_geometry ct_image PRIVATE TBB::tbb ct_warnings)
