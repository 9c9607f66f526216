#include "curves/bspline_curve.h"
