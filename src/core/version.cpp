#include "cgc/core/version.hpp"

namespace cgc {
const char* version() { return CGC_VERSION; }
}
