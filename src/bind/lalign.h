/* lalign: the bonelab.align_core C module (principal-axes frames and ICP). */
#ifndef BONELAB_LALIGN_H
#define BONELAB_LALIGN_H
#include <lua.h>
int luaopen_bonelab_align_core(lua_State *L);
#endif
