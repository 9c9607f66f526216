#include "curves/basis_matrices.h"

#include <gtest/gtest.h>
