#include "curves/types.h"

#include <glm/common.hpp>

namespace ct {

void Aabb::extend(const Vec3& p) {
  lo = glm::min(lo, p);
  hi = glm::max(hi, p);
}

void Aabb::extend(const Aabb& b) {
  if (b.empty()) return;
  extend(b.lo);
  extend(b.hi);
}

bool Aabb::contains(const Vec3& p, double eps) const {
  return p.x >= lo.x - eps && p.y >= lo.y - eps && p.z >= lo.z - eps && p.x <= hi.x + eps &&
         p.y <= hi.y + eps && p.z <= hi.z + eps;
}

}  // namespace ct
