ct_add_gtest(curves_tests
  SOURCES
    basis_matrices_test.cpp
  LIBS ct_curves)
