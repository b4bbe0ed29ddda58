// Deliberately links malloc and operator new: the link check must reject this image.
#include <stdlib.h>

#include <new>

int main() {
  volatile int n = 4;
  void* p = malloc(n);
  int* q = new (std::nothrow) int(n);
  int ok = p != nullptr && q != nullptr;
  free(p);
  delete q;
  return ok ? 0 : 1;
}
