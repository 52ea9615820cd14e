/* words: Lua's names and reserved words (see words.h). */
#include "repl/words.h"

#include <string.h>

const char *const words_reserved[] = {
  "and", "break", "do", "else", "elseif", "end", "false", "for", "function", "goto", "if", "in",
  "local", "nil", "not", "or", "repeat", "return", "then", "true", "until", "while", NULL};

static int is_letter(char c) {
  return c == '_' || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z');
}

int words_is_name(const char *s, size_t len) {
  if (len == 0 || !is_letter(s[0])) return 0;
  for (size_t i = 1; i < len; i++)
    if (!is_letter(s[i]) && !(s[i] >= '0' && s[i] <= '9')) return 0;
  return 1;
}

int words_is_reserved(const char *s, size_t len) {
  for (const char *const *w = words_reserved; *w; w++)
    if (strlen(*w) == len && memcmp(*w, s, len) == 0) return 1;
  return 0;
}
