/* lhausdorff: the bonelab.hausdorff module (hausdorff(a, b [, opts]) and its result objects). */
#ifndef BONELAB_LHAUSDORFF_H
#define BONELAB_LHAUSDORFF_H

#include <lua.h>

int luaopen_bonelab_hausdorff(lua_State *L);
#endif
