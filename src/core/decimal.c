/* decimal: the numbers of text mesh files (see decimal.h). */
#include "decimal.h"

#include <ctype.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static int is_digit(char c) { return c >= '0' && c <= '9'; }

/* Whether w is all one decimal, as decimal.h defines it. Checked before strtod, which also reads hex
 * floats, "nan(...)", "infinity", and in another locale another decimal point. */
static int is_decimal(const char *w) {
  const char *p = w;
  if (*p == '+' || *p == '-') p++;
  int digits = 0;
  while (is_digit(*p)) p++, digits++;
  if (*p == '.') {
    p++;
    while (is_digit(*p)) p++, digits++;
  }
  if (!digits) return 0;
  if (*p == 'e' || *p == 'E') {
    p++;
    if (*p == '+' || *p == '-') p++;
    if (!is_digit(*p)) return 0;
    while (is_digit(*p)) p++;
  }
  return *p == '\0';
}

static int same_word(const char *a, const char *b) {
  for (; *a && *b; a++, b++)
    if (tolower((unsigned char)*a) != *b) return 0;
  return *a == *b;
}

static int is_non_finite(const char *w) {
  if (*w == '+' || *w == '-') w++;
  return same_word(w, "nan") || same_word(w, "inf") || same_word(w, "infinity");
}

static decimal_status_t syntax(const char *w) {
  if (is_decimal(w)) return DECIMAL_OK;
  return is_non_finite(w) ? DECIMAL_NOT_FINITE : DECIMAL_NOT_A_NUMBER;
}

decimal_status_t decimal_float(const char *word, float *value) {
  decimal_status_t s = syntax(word);
  if (s != DECIMAL_OK) return s;
  char *end;
  float v = strtof(word, &end);
  if (*end) return DECIMAL_NOT_A_NUMBER; /* another locale's decimal point: never a silent wrong value */
  if (isinf(v)) return DECIMAL_TOO_LARGE;
  *value = v;
  return DECIMAL_OK;
}

decimal_status_t decimal_double(const char *word, double *value) {
  decimal_status_t s = syntax(word);
  if (s != DECIMAL_OK) return s;
  char *end;
  double v = strtod(word, &end);
  if (*end) return DECIMAL_NOT_A_NUMBER;
  if (isinf(v)) return DECIMAL_TOO_LARGE;
  *value = v;
  return DECIMAL_OK;
}

const char *decimal_problem(decimal_status_t status, const char *type) {
  switch (status) {
  case DECIMAL_OK: return "a number";
  case DECIMAL_NOT_A_NUMBER: return "not a number";
  case DECIMAL_NOT_FINITE: return "not a finite number";
  case DECIMAL_TOO_LARGE: return strcmp(type, "float") == 0 ? "too large for a float" : "too large for a double";
  }
  return "not a number";
}
