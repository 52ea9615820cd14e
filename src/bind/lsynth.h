/* lsynth: the C half of the synth module (long bones, their measurement, scan defects, bonelab.rng);
 * lua/bonelab/synth.lua builds populations on top of it. */
#ifndef BONELAB_LSYNTH_H
#define BONELAB_LSYNTH_H

#include <lua.h>

int luaopen_bonelab_synth_core(lua_State *L);
#endif
