/* histfile: the REPL's history file: ~/.bonelab_history, or $BONELAB_HISTORY (empty: no file).
 *
 * One entry a line, after the header line "#bonelab history 2": a chunk of several lines stays one entry,
 * its newlines written as \n and its backslashes as \\. A file without the header (from an older bonelab)
 * is read one entry a line. Each chunk is saved as soon as it is entered, so that it is kept when the
 * session ends by os.exit or a signal: the file is read again (so that another session's entries are
 * kept too), the chunk added, the whole cut to its last max_entries entries, and written atomically
 * (atomic_file.h), readable by its owner only: a crash or a full disk leaves the old file or the new one. */
#ifndef BONELAB_REPL_HISTFILE_H
#define BONELAB_REPL_HISTFILE_H

#define HISTFILE_HEADER "#bonelab history 2"

void histfile_open(int max_entries);
void histfile_remember(const char *chunk);
void histfile_close(void);
#endif
