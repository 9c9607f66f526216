# All third-party packages come from Debian 12 (see scripts/setup).
find_package(glm REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(TBB REQUIRED)
find_package(embree 3.13 REQUIRED)
find_package(OpenImageIO 2.4 REQUIRED)

# Debian's OpenImageIOTargets.cmake names /usr/include/opencv4 as an include
# directory of the imported target. That folder only exists when OpenCV's dev
# package is installed, and CMake refuses to generate with a missing imported
# include directory. Strip entries that do not exist rather than depend on OpenCV.
foreach(_prop INTERFACE_INCLUDE_DIRECTORIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES)
  get_target_property(_dirs OpenImageIO::OpenImageIO ${_prop})
  if(_dirs)
    set(_kept "")
    foreach(_d IN LISTS _dirs)
      if(EXISTS "${_d}")
        list(APPEND _kept "${_d}")
      endif()
    endforeach()
    set_target_properties(OpenImageIO::OpenImageIO PROPERTIES ${_prop} "${_kept}")
  endif()
endforeach()

if(CT_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
if(CT_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()
