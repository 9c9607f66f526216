#include "curves/presets.h"
