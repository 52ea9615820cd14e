/* lsegmentation: the bonelab.segmentation module: feature points, the marker-controlled watershed, the
 * femur's seven regions, and the segmentation object (userdata "bonelab.segmentation"), which keeps its
 * mesh alive through its user value. */
#ifndef BONELAB_LSEGMENTATION_H
#define BONELAB_LSEGMENTATION_H

#include <lua.h>

#define BL_SEGMENTATION "bonelab.segmentation"

int luaopen_bonelab_segmentation(lua_State *L);
#endif
