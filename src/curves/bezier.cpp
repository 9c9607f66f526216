#include "curves/bezier.h"
