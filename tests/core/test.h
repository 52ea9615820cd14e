/* test.h: the smallest test harness that says what failed and where. One static void per behaviour,
 * named for it; main() calls RUN(name) for each and returns the number of failures. */
#ifndef BONELAB_TEST_H
#define BONELAB_TEST_H
#include <math.h>
#include <stdio.h>
#include <string.h>

static int test_failures, test_checks;

#define CHECK(cond)                                                                   \
  do {                                                                                \
    test_checks++;                                                                    \
    if (!(cond)) {                                                                    \
      test_failures++;                                                                \
      fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, #cond);       \
    }                                                                                 \
  } while (0)

#define CHECK_NEAR(a, b, tol)                                                                   \
  do {                                                                                          \
    double a_ = (a), b_ = (b);                                                                  \
    test_checks++;                                                                              \
    if (!(fabs(a_ - b_) <= (tol))) {                                                            \
      test_failures++;                                                                          \
      fprintf(stderr, "%s:%d: %s = %.17g, expected %s = %.17g (tolerance %g)\n", __FILE__,      \
              __LINE__, #a, a_, #b, b_, (double)(tol));                                          \
    }                                                                                           \
  } while (0)

#define CHECK_CONTAINS(haystack, needle)                                                       \
  do {                                                                                         \
    const char *h_ = (haystack), *n_ = (needle);                                               \
    test_checks++;                                                                             \
    if (!h_ || !strstr(h_, n_)) {                                                              \
      test_failures++;                                                                         \
      fprintf(stderr, "%s:%d: \"%s\" does not contain \"%s\"\n", __FILE__, __LINE__,           \
              h_ ? h_ : "(null)", n_);                                                         \
    }                                                                                          \
  } while (0)

#define RUN(name)                          \
  do {                                     \
    int before_ = test_failures;           \
    name();                                \
    if (test_failures != before_)          \
      fprintf(stderr, "FAIL %s\n", #name); \
  } while (0)

#define TEST_SUMMARY()                                                                 \
  (fprintf(stderr, "%d checks, %d failures\n", test_checks, test_failures), test_failures != 0)

#endif
