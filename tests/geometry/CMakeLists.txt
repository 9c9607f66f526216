# tests for the geometry layer
ct_add_gtest(geometry_tests
  SOURCES
    chords_test.cpp
    curve_lowering_test.cpp
    curve_split_test.cpp
    embree_scene_test.cpp
    spawn_ray_test.cpp
  LIBS ct_geometry)
