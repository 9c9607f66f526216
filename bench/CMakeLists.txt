# Google Benchmark binaries. Performance figures come from here, never from tests.
add_executable(curves_bench curves_bench.cpp)
target_link_libraries(curves_bench PRIVATE ct_curves benchmark::benchmark ct_warnings)
add_executable(geometry_bench geometry_bench.cpp)
target_link_libraries(geometry_bench PRIVATE ct_geometry benchmark::benchmark ct_warnings)

# The issue-7 harness: strand-field generator, curvetrace vs raw Embree, scale (docs/performance.md).
add_executable(strand_bench strand_bench.cpp strand_field.cpp raw_embree.cpp)
target_include_directories(strand_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(strand_bench PRIVATE ct_render ct_geometry ct_scene nlohmann_json::nlohmann_json embree TBB::tbb ct_warnings)
if(CT_BUILD_TESTS)
  # Seconds; prints its figures; fails only on a crash or a curvetrace/Embree disagreement.
  add_test(NAME strand_bench_quick COMMAND strand_bench --quick)
  set_tests_properties(strand_bench_quick PROPERTIES TIMEOUT 300 LABELS bench)
endif()
