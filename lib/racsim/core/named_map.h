#pragma once
// An ordered map from names to values, read from a YAML mapping whose keys
// are user-chosen (task names). Keeps the file's order.

#include <string>
#include <utility>
#include <vector>

namespace racsim {

template <class T>
struct NamedMap {
  std::vector<std::pair<std::string, T>> items;

  T* find(const std::string& name) {
    for (auto& [k, v] : items)
      if (k == name) return &v;
    return nullptr;
  }
  const T* find(const std::string& name) const {
    for (const auto& [k, v] : items)
      if (k == name) return &v;
    return nullptr;
  }
  T& operator[](const std::string& name) {
    if (T* p = find(name)) return *p;
    items.emplace_back(name, T{});
    return items.back().second;
  }
  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& kv : items) out.push_back(kv.first);
    return out;
  }
};

}  // namespace racsim
