/* atomic_file: files that are complete or absent, for every writer of results (meshes, PNG images, the
 * experiment's tables, cells and caches).
 *
 * The data goes to a temporary file beside the destination, dir/.name.ext.tmp-HOST-PID-XXXXXX: the same
 * folder, since a rename is atomic only within one file system; hidden, and without the destination's
 * extension, so that neither a listing of results (*.lua, *.png) nor a reader counts it; HOST (its letters
 * and digits, others as '_') and PID name the writer, so that one killed mid-write can be told from one
 * that writes (the cell runner removes the first kind). Writers that choose the format by the extension
 * (OpenMesh) ask for dir/.name.tmp-HOST-PID-XXXXXX.ext instead. It is synced to disk and renamed over the
 * destination, and the folder is synced. After a write error (a full disk), a kill or a power loss the
 * destination is the old file or the new one, never a partial one, and no temporary file is left behind
 * by an error. A file size limit (ulimit -f) is such an error ("file too large") only if SIGXFSZ is
 * ignored, as the bonelab program does (main.c); by default the signal ends the process mid-write.
 *
 * A destination that exists and is not a regular file (a device such as /dev/null or /dev/full, a FIFO, a
 * folder) is refused: a rename would replace it, even a device, for a program run as root. */
#ifndef BONELAB_ATOMIC_FILE_H
#define BONELAB_ATOMIC_FILE_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Creates the temporary file of path (ending in path's extension when keep_extension), open for writing, with the permissions any new file gets (0666 less
 * the umask). Returns its descriptor, which the caller closes, and sets *tmp to its name (malloc'ed: the
 * caller frees it). On failure returns -1, sets *tmp to NULL and writes the reason, lower case ("no such
 * file or directory", "not a regular file"), to problem (len bytes). */
int atomic_file_create(const char *path, int keep_extension, char **tmp, char *problem, size_t len);

/* Once the temporary file tmp is written and closed: syncs it to disk, renames it over path and syncs the
 * folder. Returns 0, or -1 with the reason in problem; the temporary file is then removed. */
int atomic_file_commit(const char *tmp, const char *path, char *problem, size_t len);

/* After a failure of the writer: removes the temporary file and frees its name (NULL does nothing). */
void atomic_file_discard(char *tmp);

/* strerror(e) in lower case, as bonelab's messages are: "no space left on device". */
const char *atomic_file_strerror(int e, char *buf, size_t len);

#ifdef __cplusplus
}
#endif
#endif
