#include "scene/scene_desc.h"
