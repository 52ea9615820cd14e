/* bonelab: opens the whole Lua surface of bonelab in a state.
 *
 * The C modules are registered in package.preload ("bonelab.mesh", ...), and a searcher finds the embedded
 * Lua library of lua/ ("bonelab", "bonelab.help", ...), so `require "bonelab"` works from any directory. */
#ifndef BONELAB_BONELAB_H
#define BONELAB_BONELAB_H

#include <lua.h>

void bonelab_openlibs(lua_State *L);
/* Sets the modules of require "bonelab" as globals (mesh, hausdorff, ..., help), as the REPL has them. */
int bonelab_setglobals(lua_State *L);
#endif
