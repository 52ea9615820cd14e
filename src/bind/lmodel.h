/* lmodel: the bonelab.model_core C module (content hashes for model.lua's cache). */
#ifndef BONELAB_LMODEL_H
#define BONELAB_LMODEL_H
#include <lua.h>
int luaopen_bonelab_model_core(lua_State *L);
#endif
