#include "curves/basis_matrices.h"
