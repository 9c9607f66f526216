# SceneDesc -> backend-neutral curve buffers -> Embree. Embree appears here and in render/ only.
add_library(ct_geometry STATIC
  geometry_placeholder.cpp
)
target_include_directories(ct_geometry PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(ct_geometry PUBLIC ct_scene ct_curves embree PRIVATE TBB::tbb ct_warnings)
