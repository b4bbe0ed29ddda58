// Deliberately links malloc: the link check must reject this image.
#include <stdlib.h>

int main() {
  volatile int n = 4;
  void* p = malloc(n);
  const int ok = p != nullptr;
  free(p);
  return ok ? 0 : 1;
}
