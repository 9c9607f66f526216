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
