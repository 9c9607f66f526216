# tests for the image layer
ct_add_gtest(image_tests
  SOURCES
    colormap_test.cpp
    diff_test.cpp
    flip_test.cpp
    image_io_test.cpp
    image_ops_test.cpp
    noise_aware_test.cpp
    stat_math_test.cpp
  LIBS ct_image OpenImageIO::OpenImageIO)
