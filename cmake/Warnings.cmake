# One interface target carries the project's warning and sanitizer flags; every
# project target links it, third-party headers are included as SYSTEM.
add_library(ct_warnings INTERFACE)
target_compile_options(ct_warnings INTERFACE -Wall -Wextra -Wpedantic -Wnon-virtual-dtor)
# GCC 12 reports -Wrestrict false positives inside libstdc++'s std::string
# concatenation at -O2/-O3 (GCC bug 105329); they are not about our code.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(ct_warnings INTERFACE -Wno-restrict)
endif()
if(CT_WERROR)
  target_compile_options(ct_warnings INTERFACE -Werror)
endif()
if(CT_SANITIZE)
  target_compile_options(ct_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                               -fno-sanitize-recover=undefined)
  target_link_options(ct_warnings INTERFACE -fsanitize=address,undefined)
endif()
