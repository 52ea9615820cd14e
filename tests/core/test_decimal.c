/* test_decimal: which words of a text mesh file are numbers, and why the others are not. */
#include <float.h>

#include "decimal.h"
#include "test.h"

static decimal_status_t as_float(const char *w) {
  float v;
  return decimal_float(w, &v);
}

static decimal_status_t as_double(const char *w) {
  double v;
  return decimal_double(w, &v);
}

static void decimalsAreNumbers(void) {
  const char *ok[] = {"0", "-0", "+1", "1.", ".5", "-.5e-3", "1e5", "1E+05", "3.4028234e38", "1e-50", "007"};
  for (size_t i = 0; i < sizeof ok / sizeof ok[0]; i++) {
    CHECK(as_float(ok[i]) == DECIMAL_OK);
    CHECK(as_double(ok[i]) == DECIMAL_OK);
  }
  float f = 1;
  CHECK(decimal_float("1e-50", &f) == DECIMAL_OK && f == 0); /* too small: 0, as >> reads it */
  CHECK(decimal_float("0.1", &f) == DECIMAL_OK && f == 0.1f);
  double d = 0;
  CHECK(decimal_double("0.1", &d) == DECIMAL_OK && d == 0.1);
}

static void otherWordsAreNotNumbers(void) {
  const char *bad[] = {"", "-", ".", "e5", "1e", "1e+", "1.2.3", "abc", "1,5", "0x1p3", "0x10", " 1", "1 ", "nan(1)",
                       "1.#QNAN", "--1"};
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    CHECK(as_float(bad[i]) == DECIMAL_NOT_A_NUMBER);
    CHECK(as_double(bad[i]) == DECIMAL_NOT_A_NUMBER);
  }
}

static void nanAndInfinityAreNotFinite(void) {
  const char *words[] = {"nan", "NaN", "-nan", "inf", "+INF", "-inf", "Infinity"};
  for (size_t i = 0; i < sizeof words / sizeof words[0]; i++) {
    CHECK(as_float(words[i]) == DECIMAL_NOT_FINITE);
    CHECK(as_double(words[i]) == DECIMAL_NOT_FINITE);
  }
}

static void tooLargeForItsType(void) {
  CHECK(as_float("1e39") == DECIMAL_TOO_LARGE);
  CHECK(as_float("-1e39") == DECIMAL_TOO_LARGE);
  CHECK(as_double("1e39") == DECIMAL_OK);
  CHECK(as_double("1e999") == DECIMAL_TOO_LARGE);
  CHECK(as_double("-1e309") == DECIMAL_TOO_LARGE);
  CHECK(strcmp(decimal_problem(DECIMAL_TOO_LARGE, "float"), "too large for a float") == 0);
  CHECK(strcmp(decimal_problem(DECIMAL_TOO_LARGE, "double"), "too large for a double") == 0);
  CHECK(strcmp(decimal_problem(DECIMAL_NOT_FINITE, "float"), "not a finite number") == 0);
  CHECK(strcmp(decimal_problem(DECIMAL_NOT_A_NUMBER, "float"), "not a number") == 0);
}

static void valueIsUntouchedOnFailure(void) {
  float f = 7;
  double d = 7;
  CHECK(decimal_float("nan", &f) != DECIMAL_OK && f == 7);
  CHECK(decimal_double("1e999", &d) != DECIMAL_OK && d == 7);
}

int main(void) {
  RUN(decimalsAreNumbers);
  RUN(otherWordsAreNotNumbers);
  RUN(nanAndInfinityAreNotFinite);
  RUN(tooLargeForItsType);
  RUN(valueIsUntouchedOnFailure);
  return TEST_SUMMARY();
}
