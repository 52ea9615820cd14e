/* line: the REPL's input, one line at a time.
 *
 * On a terminal: readline (editing, Tab completion, a bounded history file), with Ctrl-C clearing the line
 * being typed instead of ending the program. Otherwise: a plain read, with the prompt and the line read
 * written to stdout. */
#ifndef BONELAB_REPL_LINE_H
#define BONELAB_REPL_LINE_H

#include <lua.h>

typedef enum line_status {
  LINE_OK,     /* *out holds the line, without its newline; the caller frees it */
  LINE_EOF,    /* Ctrl-D, or the end of the input */
  LINE_CANCEL, /* Ctrl-C while typing: drop what was typed so far */
} line_status;

#define LINE_HISTORY_MAX 1000 /* entries kept in the history file */

/* Starts reading for the REPL of L (which Tab completion walks); loads the history file. */
void line_open(lua_State *L);
void line_close(void);

line_status line_read(const char *prompt, char **out);

/* Adds a chunk the user entered to the history and its file. */
void line_remember(const char *chunk);
#endif
