#include "mcnn/cerebellum/granular_layer_registry.hpp"

#include "mcnn/cerebellum/lwpr_granular_layer.hpp"

#include <fmt/format.h>

#include <map>
#include <mutex>
#include <stdexcept>

namespace mcnn::cerebellum {

namespace {

struct Entry {
  std::string doc;
  GranularLayerFactory make;
};

struct Registry {
  std::mutex mutex;
  std::map<std::string, Entry> entries;
  Registry() {
    entries.emplace(
        kLwprGranular,
        Entry{"Locally Weighted Projection Regression (the thesis's granular layer), settings: the LWPR keys",
              [](const CircuitParameters& p) { return std::make_unique<LwprGranularLayer>(p.lwpr); }});
  }
};

Registry& registry() {
  static Registry r;
  return r;
}

}  // namespace

void register_granular_layer(const std::string& name, const std::string& doc, GranularLayerFactory factory) {
  if (name.empty() || name == kExternalGranular) {
    throw std::invalid_argument(fmt::format("granular layer name '{}' is reserved", name));
  }
  if (!factory) throw std::invalid_argument(fmt::format("granular layer '{}': the factory must not be empty", name));
  Registry& r = registry();
  const std::lock_guard<std::mutex> lock(r.mutex);
  if (!r.entries.emplace(name, Entry{doc, std::move(factory)}).second) {
    throw std::invalid_argument(fmt::format("granular layer '{}' is already registered", name));
  }
}

bool granular_layer_registered(const std::string& name) {
  Registry& r = registry();
  const std::lock_guard<std::mutex> lock(r.mutex);
  return r.entries.count(name) != 0;
}

std::vector<std::string> granular_layer_names() {
  Registry& r = registry();
  const std::lock_guard<std::mutex> lock(r.mutex);
  std::vector<std::string> names;
  for (const auto& [name, entry] : r.entries) names.push_back(name);
  return names;
}

std::unique_ptr<GranularLayer> make_granular_layer(const CircuitParameters& params) {
  if (params.granular == kExternalGranular) return nullptr;
  GranularLayerFactory make;
  {
    Registry& r = registry();
    const std::lock_guard<std::mutex> lock(r.mutex);
    const auto it = r.entries.find(params.granular);
    if (it == r.entries.end()) {
      std::string known = kExternalGranular;
      for (const auto& [name, entry] : r.entries) known += ", " + name;
      throw std::invalid_argument(
          fmt::format("granular layer '{}' is not registered (known: {})", params.granular, known));
    }
    make = it->second.make;
  }
  std::unique_ptr<GranularLayer> layer = make(params);
  if (!layer)
    throw std::invalid_argument(fmt::format("granular layer '{}': its factory returned nothing", params.granular));
  return layer;
}

}  // namespace mcnn::cerebellum
