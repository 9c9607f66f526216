#include "scene/scene_desc.h"

#include <algorithm>
#include <functional>
#include <limits>
#include <mutex>
#include <ostream>
#include <set>
#include <stdexcept>
#include <string>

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

double RadiusValues::at(std::size_t i) const {
  if (i >= m_size) {
    throw std::out_of_range("radius value " + std::to_string(i) + " of " + std::to_string(m_size));
  }
  return data()[i];
}

void RadiusValues::push_back(double v) {
  if (m_size == m_capacity) reserve(2 * static_cast<std::size_t>(m_capacity));
  data()[m_size++] = v;
}

void RadiusValues::resize(std::size_t n) {
  reserve(n);
  std::fill(data() + m_size, data() + std::max<std::size_t>(n, m_size), 0.0);
  m_size = static_cast<std::uint32_t>(n);
}

void RadiusValues::assign(const double* v, std::size_t n) {
  reserve(n);
  std::copy(v, v + n, data());
  m_size = static_cast<std::uint32_t>(n);
}

void RadiusValues::reserve(std::size_t n) {
  if (n <= m_capacity) return;
  if (n > std::numeric_limits<std::uint32_t>::max()) throw std::length_error("too many radius values");
  auto* heap = new double[n];
  std::copy(data(), data() + m_size, heap);
  release();
  m_store.heap = heap;
  m_capacity = static_cast<std::uint32_t>(n);
}

void RadiusValues::take(RadiusValues& o) noexcept {
  m_size = o.m_size;
  m_capacity = o.m_capacity;
  m_store = o.m_store;  // the heap pointer, or the values themselves
  o.m_size = 0;
  o.m_capacity = kLocal;
}

void RadiusValues::release() noexcept {
  if (onHeap()) delete[] m_store.heap;
  m_capacity = kLocal;
}

bool operator==(const RadiusValues& a, const RadiusValues& b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end());
}

bool operator==(const RadiusValues& a, const std::vector<double>& b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end());
}

}  // namespace ct
