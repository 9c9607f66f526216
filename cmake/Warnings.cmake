# One interface target carries the project's warning and sanitizer flags; every
# project target links it, third-party headers are included as SYSTEM.
add_library(ct_warnings INTERFACE)
target_compile_options(ct_warnings INTERFACE -Wall -Wextra -Wpedantic -Wnon-virtual-dtor)
if(CT_WERROR)
  target_compile_options(ct_warnings INTERFACE -Werror)
endif()
if(CT_SANITIZE)
  target_compile_options(ct_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                               -fno-sanitize-recover=undefined)
  target_link_options(ct_warnings INTERFACE -fsanitize=address,undefined)
endif()
