/* lexperiment: the bonelab.experiment_core C module: content hashes, atomic files and the process helpers
 * (a monotonic clock, sleep, isatty, pids) that experiment.lua's workers and results folder need. */
#ifndef BONELAB_LEXPERIMENT_H
#define BONELAB_LEXPERIMENT_H
#include <lua.h>
int luaopen_bonelab_experiment_core(lua_State *L);
#endif
