#include "curves/lagrange_curve.h"
