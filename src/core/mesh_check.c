/* mesh_check: being written */
#include "mesh_check.h"
