/* placeholder program: runs a script; replaced by the full lua.c-like driver */
#include <lauxlib.h>
#include <lualib.h>
#include <stdio.h>
#include "bonelab.h"
int main(int argc, char **argv) {
  lua_State *L = luaL_newstate();
  luaL_openlibs(L);
  bonelab_openlibs(L);
  bonelab_setglobals(L);
  int st = luaL_dofile(L, argc > 1 ? argv[1] : NULL);
  if (st != LUA_OK) fprintf(stderr, "bonelab: %s\n", lua_tostring(L, -1));
  lua_close(L);
  return st == LUA_OK ? 0 : 1;
}
