// Sanitizer canary (IBR_SANITIZE builds only; tests/sanitize/check-sanitizers.sh): one
// deliberate fault per mode, so the suite proves that a sanitizer report really fails a test
// in build-asan/ rather than trusting that the flags took effect.
//   canary heap-overflow     reads one int past a heap array      (AddressSanitizer)
//   canary use-after-free    reads a freed int                    (AddressSanitizer)
//   canary signed-overflow   INT_MAX + 1                          (UndefinedBehaviorSanitizer)
//   canary leak              loses a heap allocation              (LeakSanitizer)
//   canary clean             does nothing wrong: exit 0
// Exit 0 means no report; any other status is the sanitizer's (or 2 for a bad mode).
#include <climits>
#include <cstdio>
#include <cstring>

namespace {
// Volatile sinks keep the optimizer from removing the faulty accesses.
volatile int g_sink = 0;
int* volatile g_lost = nullptr;
}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: canary heap-overflow|use-after-free|signed-overflow|leak|clean\n");
    return 2;
  }
  const char* mode = argv[1];
  if (std::strcmp(mode, "heap-overflow") == 0) {
    int* a = new int[4]();
    volatile int i = 4;
    g_sink = a[i];
    delete[] a;
  } else if (std::strcmp(mode, "use-after-free") == 0) {
    int* a = new int(1);
    delete a;
    g_sink = *a;
  } else if (std::strcmp(mode, "signed-overflow") == 0) {
    volatile int big = INT_MAX;
    g_sink = big + 1;
  } else if (std::strcmp(mode, "leak") == 0) {
    g_lost = new int[64]();
    g_lost = nullptr;
  } else if (std::strcmp(mode, "clean") != 0) {
    std::fprintf(stderr, "canary: unknown mode '%s'\n", mode);
    return 2;
  }
  return 0;
}
