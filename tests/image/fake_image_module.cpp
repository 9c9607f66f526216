// A stand-in for curvetrace_oiio.so from another build: the right entry point, but a table
// of another version (and no functions). image_module_test.cpp points
// CURVETRACE_IMAGE_MODULE at it and expects the loader to refuse it with a message.
#include "image/image_backend.h"

extern "C" __attribute__((visibility("default"))) const ct::ImageBackend*
curvetrace_image_backend() {
  static const ct::ImageBackend table = [] {
    ct::ImageBackend b;
    b.version = 999;
    b.size = sizeof(ct::ImageBackend);
    return b;
  }();
  return &table;
}
