/* words: Lua's names and reserved words, for the REPL's completion (which offers them) and for its echo of
 * tables (which writes a key as name = ... only when it is a name). */
#ifndef BONELAB_REPL_WORDS_H
#define BONELAB_REPL_WORDS_H

#include <stddef.h>

extern const char *const words_reserved[]; /* "and", "break", ..., NULL */

/* A name in Lua's sense: a letter or '_', then letters, digits and '_'. Reserved words are names too. */
int words_is_name(const char *s, size_t len);
int words_is_reserved(const char *s, size_t len);
#endif
