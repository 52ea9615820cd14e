/* bench_gen_stl: writes a closed torus of n x n vertices (2 n^2 triangles) as binary STL, the input of
 * scripts/bench/load. Usage: bench_gen_stl out.stl [n = 1000] */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void corner(unsigned char *rec, int n, int i, int j) {
  const double pi = 3.14159265358979323846, R = 60, r = 20;
  double u = 2 * pi * (i % n) / n, v = 2 * pi * (j % n) / n;
  float p[3] = {(float)((R + r * cos(v)) * cos(u)), (float)((R + r * cos(v)) * sin(u)), (float)(r * sin(v))};
  memcpy(rec, p, sizeof p);
}

int main(int argc, char **argv) {
  if (argc < 2) {
    fprintf(stderr, "usage: bench_gen_stl out.stl [n]\n");
    return 2;
  }
  int n = argc > 2 ? atoi(argv[2]) : 1000;
  FILE *f = fopen(argv[1], "wb");
  if (!f) {
    perror(argv[1]);
    return 1;
  }
  unsigned char header[84] = "bonelab benchmark torus";
  uint32_t ntri = (uint32_t)(2 * n * n);
  memcpy(header + 80, &ntri, 4);
  fwrite(header, 1, 84, f);
  unsigned char rec[50] = {0};
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++) {
      int quad[4][2] = {{i, j}, {i + 1, j}, {i + 1, j + 1}, {i, j + 1}};
      int tri[2][3] = {{0, 1, 2}, {0, 2, 3}};
      for (int t = 0; t < 2; t++) {
        for (int k = 0; k < 3; k++) corner(rec + 12 + 12 * k, n, quad[tri[t][k]][0], quad[tri[t][k]][1]);
        fwrite(rec, 1, 50, f);
      }
    }
  return fclose(f) == 0 ? 0 : 1;
}
