/* mesh_transform: being written */
#include "mesh_transform.h"
