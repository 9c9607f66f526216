# Google Benchmark binaries. Performance figures come from here, never from tests.
add_executable(curves_bench curves_bench.cpp)
target_link_libraries(curves_bench PRIVATE ct_curves benchmark::benchmark ct_warnings)
add_executable(geometry_bench geometry_bench.cpp)
target_link_libraries(geometry_bench PRIVATE ct_geometry benchmark::benchmark ct_warnings)
