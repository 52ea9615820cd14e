/* test_mesh_io_shared: loads the real bone meshes of ../shared/data (BONELAB_SHARED_DATA) in every format
 * they come in: femur-ct binary STL, femur-pca ASCII OFF, vhp-female ASCII STL in metres. A user does not
 * have them: without them the test says so and exits 77 (skipped). */
#include <dirent.h>
#include <stdlib.h>

#include "mesh.h"
#include "mesh_io.h"
#include "test.h"

static const char *root;

/* every file of a folder with the extension loads, and looks like a femur-sized closed-ish bone */
static int load_folder(const char *folder, const char *ext, double scale, size_t min_vertices) {
  char path[1024];
  snprintf(path, sizeof path, "%s/%s", root, folder);
  DIR *d = opendir(path);
  if (!d) return 0;
  int n = 0;
  for (struct dirent *e; (e = readdir(d));) {
    size_t len = strlen(e->d_name);
    if (len < 5 || strcmp(e->d_name + len - 4, ext) != 0) continue;
    char file[1400], err[BL_ERRLEN];
    snprintf(file, sizeof file, "%s/%s", path, e->d_name);
    mesh_load_options_t o = {.scale = scale};
    mesh_t *m = mesh_load(file, &o, err);
    CHECK(m != NULL);
    if (!m) {
      fprintf(stderr, "  %s\n", err);
      continue;
    }
    CHECK(m->nvertices >= min_vertices);
    CHECK(m->nfaces >= m->nvertices); /* a closed surface has about twice as many faces as vertices */
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (size_t i = 0; i < m->nvertices; i++)
      for (int c = 0; c < 3; c++) {
        lo[c] = fmin(lo[c], m->vertices[3 * i + c]);
        hi[c] = fmax(hi[c], m->vertices[3 * i + c]);
      }
    double extent = fmax(hi[0] - lo[0], fmax(hi[1] - lo[1], hi[2] - lo[2]));
    CHECK(extent > 20 && extent < 600); /* millimetres: metatarsals to femurs */
    if (!(extent > 20 && extent < 600)) fprintf(stderr, "  %s: extent %g mm\n", file, extent);
    mesh_free(m);
    n++;
  }
  closedir(d);
  fprintf(stderr, "  %s: %d meshes\n", folder, n);
  return n;
}

static void femurCtBinaryStl(void) { CHECK(load_folder("femur-ct", ".stl", 1, 8000) == 9); }
static void femurPcaOff(void) { CHECK(load_folder("femur-pca", ".off", 1, 11649) == 10); }
static void vhpFemaleAsciiStlInMetres(void) { CHECK(load_folder("vhp-female", ".stl", 1000, 100) > 0); }

int main(void) {
  root = getenv("BONELAB_SHARED_DATA");
  char probe[1024];
  snprintf(probe, sizeof probe, "%s/femur-ct", root ? root : "");
  DIR *d = root ? opendir(probe) : NULL;
  if (!d) {
    fprintf(stderr, "skipped: the shared bone data is not here (BONELAB_SHARED_DATA=%s)\n", root ? root : "");
    return 77;
  }
  closedir(d);
  RUN(femurCtBinaryStl);
  RUN(femurPcaOff);
  RUN(vhpFemaleAsciiStlInMetres);
  return TEST_SUMMARY();
}
