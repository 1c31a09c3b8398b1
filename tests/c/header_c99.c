/* weft.h compiles alone and included twice as C99 with -Wall -Wextra -Werror -pedantic. */
#include "weft.h"
#include "weft.h"

int weft_header_c99_check(void);
int weft_header_c99_check(void) { return (int)WEFT_OK + WEFT_VERSION_MAJOR; }
