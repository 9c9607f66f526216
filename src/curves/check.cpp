#include "curves/check.h"

namespace ct {

void checkFailed(const char* expr, const char* file, int line) {
  throw std::logic_error(std::string("internal error: CT_CHECK(") + expr + ") failed at " + file +
                         ":" + std::to_string(line));
}

}  // namespace ct
