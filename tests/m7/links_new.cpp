// Deliberately defines and uses operator new/delete: the link check must reject this image.
#include <stddef.h>

namespace {
alignas(8) unsigned char g_pool[64];
int* volatile g_escape;  // keeps the compiler from eliding the new/delete pair
}  // namespace
__attribute__((noinline, used)) void* operator new(size_t) { return g_pool; }
__attribute__((noinline, used)) void operator delete(void*) noexcept {}
__attribute__((noinline, used)) void operator delete(void*, size_t) noexcept {}

int main() {
  g_escape = new int(3);
  const int ok = *g_escape == 3;
  delete g_escape;
  return ok ? 0 : 1;
}
