/* The checks of the C tests: CHECK counts and reports a failed condition with the thread's
 * last weft error; EXPECT checks a call's status and that its message names what it should. */
#ifndef WEFT_TEST_CHECK_H
#define WEFT_TEST_CHECK_H

#include "weft.h"

#include <stdio.h>
#include <string.h>

static int failures = 0, checks = 0;

#define CHECK(cond, ...)                                                              \
    do {                                                                              \
        ++checks;                                                                     \
        if (!(cond)) {                                                                \
            ++failures;                                                               \
            fprintf(stderr, "%s:%d: CHECK(%s) failed: ", __FILE__, __LINE__, #cond);  \
            fprintf(stderr, __VA_ARGS__);                                             \
            fprintf(stderr, " [last error: %s]\n", weft_last_error_message());       \
        }                                                                             \
    } while (0)

/* Whether `msg` contains `needle` (NULL: no requirement). */
static inline int has(const char *msg, const char *needle) {
    return needle == NULL || strstr(msg, needle) != NULL;
}

/* The call returns `expected` and the message holds both needles (NULL = no check). */
#define EXPECT(call, expected, n1, n2)                                                          \
    do {                                                                                        \
        weft_status got_ = (call);                                                              \
        const char *msg_ = weft_last_error_message();                                          \
        CHECK(got_ == (expected), "%s returned %s, expected %s", #call, weft_status_name(got_), \
              weft_status_name(expected));                                                      \
        CHECK(has(msg_, (n1)), "%s: message lacks \"%s\"", #call, (n1) ? (n1) : "");           \
        CHECK(has(msg_, (n2)), "%s: message lacks \"%s\"", #call, (n2) ? (n2) : "");           \
    } while (0)

#endif
