/* llattice: the bonelab.lattice userdata (control mesh, t-FFD binding, deform, fit). */
#ifndef BONELAB_LLATTICE_H
#define BONELAB_LLATTICE_H

#include <lua.h>

int luaopen_bonelab_lattice(lua_State *L);
#endif
