/* lregression: the bonelab.regression C module (regression.fit, regression.restore, the regression object). */
#ifndef BONELAB_LREGRESSION_H
#define BONELAB_LREGRESSION_H
#include <lua.h>
int luaopen_bonelab_regression(lua_State *L);
#endif
