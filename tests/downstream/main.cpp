// A downstream user's program: links the installed cgc and calls it.
#include <cgc/version.hpp>
#include <cstdio>
#include <cstring>

int main() {
  std::printf("cgc %s\n", cgc::version());
  return std::strlen(cgc::version()) > 0 ? 0 : 1;
}
