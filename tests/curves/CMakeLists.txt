ct_add_gtest(curves_tests
  SOURCES
    affine_test.cpp
    analysis_test.cpp
    banded_solve_test.cpp
    basis_matrices_test.cpp
    bezier_test.cpp
    bspline_test.cpp
    catmull_rom_test.cpp
    conversion_test.cpp
    hermite_test.cpp
    lagrange_curve_test.cpp
    parameterization_test.cpp
    polynomial_curve_test.cpp
    presets_test.cpp
    splines_test.cpp
    trajectories_test.cpp
  LIBS ct_curves)
