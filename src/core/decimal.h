/* decimal: the numbers of the text mesh formats (ASCII STL, PLY, OFF, OBJ), read as bonelab accepts them.
 *
 * A number is a decimal: an optional sign, digits with an optional point (digits on at least one side),
 * an optional exponent (e or E, an optional sign, digits), and nothing else. That is what C++'s >> reads
 * whole, which OpenMesh's readers use: it stops at the 'x' of "0x1p3" (reading 0, and "x1p3" as the next
 * number) and fails on "nan", "inf" and on a value beyond the type's range, after which every later read
 * of the stream fails too. So a word is refused here unless >> would read all of it, with a reason that a
 * message can name. A value too small for the type reads as 0 or a subnormal, as >> reads it.
 * The word is NUL-terminated; the value is written only on DECIMAL_OK. */
#ifndef BONELAB_DECIMAL_H
#define BONELAB_DECIMAL_H

#ifdef __cplusplus
extern "C" {
#endif

typedef enum decimal_status {
  DECIMAL_OK = 0,
  DECIMAL_NOT_A_NUMBER, /* not the syntax above: "abc", "0x1p3", "1.2.3", "1e", "" */
  DECIMAL_NOT_FINITE,   /* "nan", "inf", "infinity", in any case, with or without a sign */
  DECIMAL_TOO_LARGE,    /* a decimal beyond the type's largest value: "1e999", for a float "1e39" */
} decimal_status_t;

/* correctly rounded to float (strtof), as >> into a float reads it */
decimal_status_t decimal_float(const char *word, float *value);
decimal_status_t decimal_double(const char *word, double *value);
/* "not a number", "not a finite number", "too large for a float" (type: "float" or "double") */
const char *decimal_problem(decimal_status_t status, const char *type);

#ifdef __cplusplus
}
#endif
#endif
