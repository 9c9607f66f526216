#include "curves/piecewise_bezier_curve.h"
