# Image I/O, diff, sheets. OpenImageIO appears only in oiio_backend.cpp (image_backend.h).
add_library(ct_image STATIC
  colormap.cpp
  diff.cpp
  diff_report.cpp
  diff_verdict.cpp
  exr_header_check.cpp
  flip.cpp
  image_hash.cpp
  image_io.cpp
  image_module.cpp
  image_ops.cpp
  noise_aware.cpp
  pending_files.cpp
  pixel_classes.cpp
  png_chunk_check.cpp
  sheet_layout.cpp
  stat_math.cpp
  text.cpp
)
target_include_directories(ct_image PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(ct_image PUBLIC ct_curves PRIVATE TBB::tbb ct_warnings)

# The OIIO backend. As a module (CT_IMAGE_MODULE=ON), curvetrace_oiio.so at the top of the
# build tree beside the curvetrace executable, loaded by image_module.cpp with dlopen on
# first use: neither curvetrace nor a test executable that does not call OIIO itself has
# libOpenImageIO (and its ~260 libraries) among its DT_NEEDED entries. The module is
# self-contained: it uses no project library and nothing exported by the executable
# (-z defs checks that), and exports one symbol (hidden visibility otherwise).
if(CT_IMAGE_MODULE)
  add_library(ct_image_oiio MODULE oiio_backend.cpp)
  set_target_properties(ct_image_oiio PROPERTIES
    PREFIX ""
    OUTPUT_NAME curvetrace_oiio
    LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}
    POSITION_INDEPENDENT_CODE ON
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  target_include_directories(ct_image_oiio PRIVATE ${PROJECT_SOURCE_DIR}/src)
  # ct_warnings brings the sanitizer / fuzz instrumentation of the build, so the module is
  # compiled like the code that loads it. Clang links no sanitizer runtime into shared
  # objects (the executable provides it), so -z defs would fail there.
  target_link_libraries(ct_image_oiio PRIVATE OpenImageIO::OpenImageIO ct_warnings)
  if(NOT (CMAKE_CXX_COMPILER_ID STREQUAL "Clang" AND (CT_SANITIZE OR CT_FUZZ)))
    target_link_options(ct_image_oiio PRIVATE LINKER:-z,defs)
  endif()
  # Only the loader sees the build-tree path (keeps the other objects cacheable across
  # build folders).
  set_source_files_properties(image_module.cpp PROPERTIES COMPILE_DEFINITIONS
    "CT_IMAGE_MODULE_PATH=\"$<TARGET_FILE:ct_image_oiio>\";CT_IMAGE_MODULE_NAME=\"$<TARGET_FILE_NAME:ct_image_oiio>\"")
  target_link_libraries(ct_image PRIVATE ${CMAKE_DL_LIBS} Threads::Threads)
  # Whatever links ct_image gets the module built too (it is no link dependency).
  add_dependencies(ct_image ct_image_oiio)
  # The installed layout the loader knows: <prefix>/bin/curvetrace finds
  # <prefix>/lib/curvetrace/curvetrace_oiio.so (a fixed name, not GNUInstallDirs' multiarch
  # lib folder, because the executable computes it from its own path).
  install(TARGETS ct_image_oiio LIBRARY DESTINATION lib/curvetrace)
else()
  add_library(ct_image_oiio STATIC oiio_backend.cpp)
  target_include_directories(ct_image_oiio PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(ct_image_oiio PRIVATE OpenImageIO::OpenImageIO ct_warnings)
  target_link_libraries(ct_image PRIVATE ct_image_oiio)
endif()
