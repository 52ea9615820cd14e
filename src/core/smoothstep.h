/* smoothstep: the smooth steps from 0 (at x <= 0) to 1 (at x >= 1) that the generators' shapes and the
 * measurements' windows share. Header only: static inline functions, no state. */
#ifndef BONELAB_SMOOTHSTEP_H
#define BONELAB_SMOOTHSTEP_H

/* 3x^2 - 2x^3 on [0, 1]: zero slope at both ends (C1). */
static inline double smoothstep(double x) {
  if (x <= 0) return 0;
  if (x >= 1) return 1;
  return x * x * (3 - 2 * x);
}

/* 6x^5 - 15x^4 + 10x^3 on [0, 1]: zero slope and curvature at both ends (C2). */
static inline double smootherstep(double x) {
  if (x <= 0) return 0;
  if (x >= 1) return 1;
  return x * x * x * (x * (6 * x - 15) + 10);
}

/* The derivative of smootherstep: 30 x^2 (x - 1)^2 on [0, 1], 0 outside. */
static inline double smootherstep_slope(double x) {
  if (x <= 0 || x >= 1) return 0;
  return 30 * x * x * (x - 1) * (x - 1);
}

#endif
