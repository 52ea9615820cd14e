/* completion: Tab completion in the REPL, by walking the Lua state.
 *
 * "na<Tab>" completes globals and keywords, "a.b.c<Tab>" the fields of a.b, and "m:vo<Tab>" the methods
 * of m: functions in m itself or in the __index tables of its metatables, which is where the methods of a
 * userdata such as a mesh live. For a value of a named type, what its document says (help.members) also
 * counts: after ':' the module's functions (mesh.box) are left out, and where the chain ends in an
 * __index function (a hausdorff result) the documented methods and fields are offered. Inside a string it
 * completes file names. No metamethod runs. */
#ifndef BONELAB_REPL_COMPLETION_H
#define BONELAB_REPL_COMPLETION_H

#include <lua.h>

void completion_install(lua_State *L);
#endif
