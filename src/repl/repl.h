/* repl: bonelab's read-eval-print loop, as lua's: an expression alone prints its values, an incomplete
 * chunk continues on the next line (prompt ">> "), an error prints its message and traceback and the
 * session goes on, Ctrl-C stops the running chunk, Ctrl-D ends the session. */
#ifndef BONELAB_REPL_REPL_H
#define BONELAB_REPL_REPL_H

#include <lua.h>

void repl_run(lua_State *L);
#endif
