#include "curves/splines.h"
