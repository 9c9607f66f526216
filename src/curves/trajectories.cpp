#include "curves/trajectories.h"
