/* bind_util: argument checks and conversions shared by every binding. */
#include "bind_util.h"
