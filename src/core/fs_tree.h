/* fs_tree: folders made with their parents (mkdir -p) and removed with their contents (rm -rf), without a
 * shell: the results folders of experiments and the runner's claim folders.
 *
 * The removal never leaves the tree it was given: it descends into a folder only through a descriptor
 * opened relative to its parent with O_NOFOLLOW | O_DIRECTORY (openat), and removes every entry relative to
 * that descriptor (unlinkat), so a symbolic link inside the tree is removed as a link and what it points to
 * is never touched, even when the link is swapped in while the removal runs. */
#ifndef BONELAB_FS_TREE_H
#define BONELAB_FS_TREE_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Makes the folder path and every missing parent (mode 0755 less the umask); folders that exist already are
 * fine. Returns 0, or -1 with the reason, lower case, in problem (len bytes) and the length of the leading
 * part of path that could not be made in *failed (so "a/b/c" under a file "a/b" fails at "a/b/c" with "not a
 * directory"); a path that exists and is not a folder fails as a whole with "a file of that name exists". */
int fs_tree_make(const char *path, size_t *failed, char *problem, size_t len);

/* Removes path: a file or a symbolic link is unlinked (the link, not its target), a folder is removed with
 * everything in it. A path that does not exist is no error (the caller wants it gone). "/", "." and ".."
 * as the last part of path are refused ("invalid argument"); trailing slashes are ignored, so that "link/"
 * removes the link, not the contents of its target. Returns 0, or -1 with the reason, lower case, in problem
 * (len bytes); on failure some entries may be gone already. */
int fs_tree_remove(const char *path, char *problem, size_t len);

#ifdef __cplusplus
}
#endif
#endif
