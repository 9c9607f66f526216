# tests for the image layer
ct_add_gtest(image_tests
  SOURCES
    image_io_test.cpp
  LIBS ct_image)
