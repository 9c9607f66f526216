#include "curves/analysis.h"
