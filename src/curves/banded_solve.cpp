#include "curves/banded_solve.h"
