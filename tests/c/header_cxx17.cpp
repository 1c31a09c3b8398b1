// weft.h (twice) and weft.hpp (twice) compile as C++17 with -Wall -Wextra -Werror -pedantic.
#include "weft.h"
#include "weft.h"
#include "weft.hpp"
#include "weft.hpp"

int weft_header_cxx17_check();
int weft_header_cxx17_check() { return static_cast<int>(WEFT_METHOD_LSCM); }
