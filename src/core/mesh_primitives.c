/* mesh_primitives: being written */
#include "mesh_primitives.h"
