#pragma once
/// @file
/// A thread-safe map from names to values (factories, parsers), for the registries of plant types,
/// reference types and granular layers. Used at set-up time only.

#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace mcnn::io {

template <class Value>
class NamedRegistry {
 public:
  /// Starts with the built-in entries.
  explicit NamedRegistry(std::map<std::string, Value> builtins) : entries_(std::move(builtins)) {}
  /// Adds `value` under `name`; false (and nothing changes) if the name is taken.
  bool add(const std::string& name, Value value) {
    const std::lock_guard<std::mutex> lock(mutex_);
    return entries_.emplace(name, std::move(value)).second;
  }
  /// The value registered under `name`, if any.
  std::optional<Value> find(const std::string& name) const {
    const std::lock_guard<std::mutex> lock(mutex_);
    const auto it = entries_.find(name);
    if (it == entries_.end()) return std::nullopt;
    return it->second;
  }
  /// The registered names, sorted.
  std::vector<std::string> names() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    std::vector<std::string> out;
    for (const auto& [name, value] : entries_) out.push_back(name);
    return out;
  }

 private:
  mutable std::mutex mutex_;
  std::map<std::string, Value> entries_;
};

}  // namespace mcnn::io
