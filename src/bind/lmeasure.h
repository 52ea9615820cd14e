/* lmeasure: the bonelab.measure_core C module (long-bone parameters of a mesh in a bone frame), and the
 * tables of a femur's measurement that other modules give too (segmentation.femur). */
#ifndef BONELAB_LMEASURE_H
#define BONELAB_LMEASURE_H
#include <lua.h>
#include <stdint.h>

#include "measure_femur.h"

int luaopen_bonelab_measure_core(lua_State *L);

/* Pushes {length =, head_diameter =, ...}: the femur's parameters by femur_param_names. */
void lmeasure_pushfemurparams(lua_State *L, const double params[FEMUR_NPARAMS]);
/* Pushes {centre =, head_top =, ...}: the landmarks as 1-based vertex indices, the absent ones left out. */
void lmeasure_pushlandmarks(lua_State *L, const uint32_t lm[FEMUR_NLANDMARKS]);
#endif
