#include "curves/parameterization.h"
