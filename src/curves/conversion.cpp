#include "curves/conversion.h"
