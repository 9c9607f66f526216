# SceneDesc -> backend-neutral curve buffers -> Embree. Embree appears here and in render/ only.
add_library(ct_geometry STATIC
  curve_buffers.cpp
  chords.cpp
  curve_checks.cpp
  curve_lowering.cpp
  curve_split.cpp
  embree_handles.cpp
  embree_hits.cpp
  embree_instances.cpp
  embree_motion.cpp
  embree_scene.cpp
  flat_tessellation.cpp
  overlay_geometry.cpp
  radius_profile.cpp
  ray_offset.cpp
  ribbon_frames.cpp
)
target_include_directories(ct_geometry PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(ct_geometry PUBLIC ct_scene ct_curves embree PRIVATE TBB::tbb ct_warnings)
