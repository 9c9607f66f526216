#include "curves/catmull_rom.h"
