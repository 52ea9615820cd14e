/* lmeasure: the bonelab.measure_core C module (long-bone parameters of a mesh in a bone frame). */
#ifndef BONELAB_LMEASURE_H
#define BONELAB_LMEASURE_H
#include <lua.h>
int luaopen_bonelab_measure_core(lua_State *L);
#endif
