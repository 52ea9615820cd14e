// being written
#include "meshio.h"
