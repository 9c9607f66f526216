# The curve mathematics: depends on GLM only (no Embree, JSON or renderer).
add_library(ct_curves STATIC
  analysis.cpp
  banded_solve.cpp
  basis_matrices.cpp
  bezier.cpp
  bezier_segment_curve.cpp
  bspline_curve.cpp
  catmull_rom.cpp
  check.cpp
  conversion.cpp
  lagrange_curve.cpp
  motion_path.cpp
  parameterization.cpp
  piecewise_bezier_curve.cpp
  polynomial_curve.cpp
  presets.cpp
  splines.cpp
  trajectories.cpp
  types.cpp
)
target_include_directories(ct_curves PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(ct_curves PUBLIC glm::glm PRIVATE ct_warnings)
