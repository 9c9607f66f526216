#include "curves/polynomial_curve.h"
