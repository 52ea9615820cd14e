/* mesh_io: being written */
#include "mesh_io.h"
