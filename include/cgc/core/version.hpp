#pragma once
// The library's version, as the CMake project declares it.
namespace cgc {
const char* version();
}
