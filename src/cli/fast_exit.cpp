#include "cli/fast_exit.h"

#include <cstdio>
#include <cstdlib>
#include <iostream>

namespace ct::cli {

int exitWhenDone(int status) {
  std::cout.flush();
  std::cerr.flush();
  std::fflush(nullptr);
  if (!CT_SANITIZED) std::_Exit(status);
  return status;
}

}  // namespace ct::cli
