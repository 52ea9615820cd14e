/* lrender: the bonelab.render C module: deviation maps of meshes as PNG images (src/core/render.h). */
#ifndef BONELAB_LRENDER_H
#define BONELAB_LRENDER_H
#include <lua.h>
int luaopen_bonelab_render(lua_State *L);
#endif
