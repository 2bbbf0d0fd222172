// Deliberately links the heap and exception machinery, so the no-heap check
// can be shown to catch them (its test is registered with WILL_FAIL). This
// image is never run.
#include <cstdlib>
#include <new>

extern "C" {
// Minimal system calls so newlib's malloc and the unwinder link.
void* _sbrk(int) {
  return reinterpret_cast<void*>(-1);
}
void _exit(int) {
  for (;;) {
  }
}
int _kill(int, int) {
  return -1;
}
int _getpid() {
  return 1;
}
void* __dso_handle = nullptr;
}

extern "C" int app_main() {
  void* p = std::malloc(16);
  int* q = new int(3);
  if (p == nullptr) throw std::bad_alloc();
  std::free(p);
  delete q;
  return 0;
}
