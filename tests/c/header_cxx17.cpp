// weft.h (twice) and weft.hpp (twice) compile alone with -Wall -Wextra -Werror -pedantic (built as
// C++14, 17 and 20, with and without exceptions, by tests/c/CMakeLists.txt).
#include "weft.h"
#include "weft.h"
#include "weft.hpp"
#include "weft.hpp"

int weft_header_cxx17_check();
int weft_header_cxx17_check() { return static_cast<int>(WEFT_METHOD_LSCM); }
