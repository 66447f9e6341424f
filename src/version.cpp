// src/version.cpp — ftforce::version(): the library's own version string, from the generated
// ftforce/version.hpp (room: the build, pkg). Touches nothing else.
#include "ftforce/version.hpp"

namespace ftforce {
const char* version() noexcept { return FTFORCE_VERSION_STRING; }
}  // namespace ftforce
