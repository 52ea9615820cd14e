/* mesh_geometry: being written */
#include "mesh_geometry.h"
