/* histfile: the REPL's history file: ~/.bonelab_history, or $BONELAB_HISTORY (empty: no file). It is cut to
 * its last max_entries entries when the REPL starts and when it ends, so it stays bounded. */
#ifndef BONELAB_REPL_HISTFILE_H
#define BONELAB_REPL_HISTFILE_H

void histfile_open(int max_entries);
void histfile_remember(const char *chunk);
void histfile_close(void);
#endif
