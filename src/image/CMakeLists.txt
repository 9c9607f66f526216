# OIIO image I/O, diff, sheets. OIIO appears only here.
add_library(ct_image STATIC
  image_placeholder.cpp
)
target_include_directories(ct_image PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(ct_image PUBLIC ct_curves PRIVATE OpenImageIO::OpenImageIO TBB::tbb ct_warnings)
