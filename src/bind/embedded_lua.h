/* embedded_lua: the Lua library of lua/, compiled into the program (table made by cmake/embed_lua.cmake). */
#ifndef BONELAB_EMBEDDED_LUA_H
#define BONELAB_EMBEDDED_LUA_H
#include <stddef.h>

typedef struct bl_embedded_file {
  const char *module;   /* "bonelab.help" */
  const char *chunkname;/* "@lua/bonelab/help.lua", so tracebacks name the source file */
  const char *source;
  size_t length;
} bl_embedded_file;

extern const bl_embedded_file bl_embedded_lua[]; /* ends with an entry whose module is NULL */
#endif
