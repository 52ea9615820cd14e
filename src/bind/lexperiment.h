/* lexperiment: the bonelab.experiment_core C module: content hashes, atomic files, folders (mkdir, remove_tree:
 * fs_tree.h), worker processes (spawn, wait, kill, cores: process.h) and the other process helpers (a
 * monotonic clock, sleep, isatty, pids) that the cell runner (cells.lua) and its results folders need. */
#ifndef BONELAB_LEXPERIMENT_H
#define BONELAB_LEXPERIMENT_H
#include <lua.h>
int luaopen_bonelab_experiment_core(lua_State *L);
#endif
