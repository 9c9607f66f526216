# tests for the cli layer

# curvetrace diff end to end (runs the curvetrace and idiff executables).
ct_add_gtest(diff_cli_tests
  SOURCES
    diff_cli_test.cpp
  LIBS ct_image nlohmann_json::nlohmann_json)
add_dependencies(diff_cli_tests curvetrace)

# curvetrace sample end to end (runs the built curvetrace executable).
ct_add_gtest(cli_tests
  SOURCES
    sample_command_test.cpp
  LIBS nlohmann_json::nlohmann_json)
add_dependencies(cli_tests curvetrace)

# SIGINT/SIGTERM during render and sheet (runs the built curvetrace executable).
ct_add_gtest(signal_tests
  SOURCES
    signal_test.cpp
  LIBS ct_image)
add_dependencies(signal_tests curvetrace)

# curvetrace import end to end (writes HAIR files with ct_scene, runs the executable).
ct_add_gtest(import_cli_tests
  SOURCES
    import_cli_test.cpp
  LIBS ct_scene)
add_dependencies(import_cli_tests curvetrace)

# A big scene file: render restarts itself with the heap on huge pages (src/cli/huge_pages.h).
ct_add_gtest(huge_pages_cli_tests
  SOURCES
    huge_pages_cli_test.cpp
  LIBS ct_image)
target_include_directories(huge_pages_cli_tests PRIVATE ${PROJECT_SOURCE_DIR}/src)  # its threshold
add_dependencies(huge_pages_cli_tests curvetrace)

# The bad-input corpus tests/bad_inputs/cases.json, each case through the built executable.
ct_add_gtest(bad_inputs_tests
  SOURCES
    bad_inputs_test.cpp
  LIBS nlohmann_json::nlohmann_json)
add_dependencies(bad_inputs_tests curvetrace)

# curvetrace and its dlopen'd image module: which commands load it, and how the image
# commands fail without it (runs the built executable).
if(CT_IMAGE_MODULE)
  ct_add_gtest(image_module_cli_tests
    SOURCES
      image_module_cli_test.cpp)
  add_dependencies(image_module_cli_tests curvetrace)

  # `cmake --install` into a temporary prefix; the installed curvetrace renders, loading its
  # module from <prefix>/lib/curvetrace.
  add_test(NAME install_test
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR})
  set_tests_properties(install_test PROPERTIES TIMEOUT 120)
endif()
