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

# The OIIO backend as a dlopen'd module (src/image/image_module.h): this binary links
# ct_image but not OpenImageIO, like curvetrace. fake_image_module.so is a module "from
# another build" (wrong interface version) for the loader's error path.
if(CT_IMAGE_MODULE)
  add_library(ct_fake_image_module MODULE fake_image_module.cpp)
  set_target_properties(ct_fake_image_module PROPERTIES PREFIX "" OUTPUT_NAME fake_image_module
                                                        CXX_VISIBILITY_PRESET hidden)
  target_include_directories(ct_fake_image_module PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(ct_fake_image_module PRIVATE ct_warnings)
  ct_add_gtest(image_module_tests
    SOURCES
      image_module_test.cpp
    LIBS ct_image)
  target_compile_definitions(image_module_tests PRIVATE
    CT_IMAGE_MODULE_FILE="$<TARGET_FILE:ct_image_oiio>"
    CT_FAKE_IMAGE_MODULE_FILE="$<TARGET_FILE:ct_fake_image_module>")
  add_dependencies(image_module_tests curvetrace ct_fake_image_module)
endif()
