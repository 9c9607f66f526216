#include "scene/scene_desc.h"

#include <functional>
#include <mutex>
#include <ostream>
#include <set>

namespace ct {

FileName::FileName(std::string_view name) {
  if (name.empty()) return;
  // A Document interns its file's name once and hands out copies; parsers in parallel
  // threads only copy the pointer. The set's nodes never move, and it is never destroyed:
  // locations may be read while other statics are torn down.
  static std::mutex mutex;
  static auto& names = *new std::set<std::string, std::less<>>();
  const std::lock_guard<std::mutex> lock(mutex);
  auto it = names.find(name);
  if (it == names.end()) it = names.emplace(name).first;
  m_name = &*it;
}

const std::string& FileName::str() const {
  static const std::string empty;
  return m_name ? *m_name : empty;
}

std::ostream& operator<<(std::ostream& out, const FileName& f) { return out << f.str(); }

}  // namespace ct
