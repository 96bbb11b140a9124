#include "mcnn/cerebellum/network.hpp"

#include "io/binary_archive.hpp"
#include "mcnn/io/atomic_file.hpp"

#include <fmt/format.h>

#include <cstring>
#include <stdexcept>

namespace mcnn::cerebellum {

namespace {
constexpr char kMagic[8] = {'M', 'C', 'N', 'N', 'N', 'E', 'T', '1'};
}

Network::Network(const std::vector<CircuitParameters>& circuits) {
  circuits_.reserve(circuits.size());
  for (std::size_t m = 0; m < circuits.size(); ++m) {
    try {
      circuits_.emplace_back(circuits[m]);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(fmt::format("network circuit {}: {}", m + 1, e.what()));
    }
  }
}

void Network::save(const std::string& path) const { io::write_file_atomically(path, state_bytes()); }

void Network::load_state(const std::string& path) { load_state_bytes(io::read_file(path), path); }

std::string Network::state_bytes() const {
  std::string file(kMagic, sizeof(kMagic));
  io::detail::put_le<std::int32_t>(file, size());
  for (const Circuit& c : circuits_) {
    const std::string bytes = c.state_bytes();
    io::detail::put_le<std::int64_t>(file, static_cast<std::int64_t>(bytes.size()));
    file += bytes;
  }
  return file;
}

void Network::load_state_bytes(const std::string& bytes, const std::string& where) {
  const auto fail = [&](const std::string& why) {
    throw std::runtime_error(fmt::format("cannot load network state '{}': {}", where, why));
  };
  if (bytes.size() < sizeof(kMagic) + 4 || std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0)
    fail("not an mcnn network file");
  try {
    io::detail::BinaryReader r(bytes.data() + sizeof(kMagic), bytes.size() - sizeof(kMagic));
    int count = 0;
    r.scalar("circuit count", count);
    if (count != size()) fail(fmt::format("it holds {} circuits, this network {}", count, size()));
    // Check every circuit on a copy first, then load into the circuits themselves, so that nothing
    // changes on an error and the circuits' states keep their addresses.
    std::vector<std::string> pieces;
    std::size_t pos = sizeof(kMagic) + 4;
    for (int m = 0; m < count; ++m) {
      io::detail::BinaryReader len(bytes.data() + pos, bytes.size() - pos);
      std::int64_t n = 0;
      len.scalar("circuit size", n);
      pos += 8;
      if (n < 0 || pos + static_cast<std::size_t>(n) > bytes.size()) fail(fmt::format("circuit {}: truncated", m + 1));
      pieces.push_back(bytes.substr(pos, static_cast<std::size_t>(n)));
      Circuit check = circuits_[static_cast<std::size_t>(m)];
      check.load_state_bytes(pieces.back(), fmt::format("{} (circuit {})", where, m + 1));
      pos += static_cast<std::size_t>(n);
    }
    if (pos != bytes.size()) fail("trailing bytes");
    for (int m = 0; m < count; ++m) {
      circuits_[static_cast<std::size_t>(m)].load_state_bytes(pieces[static_cast<std::size_t>(m)],
                                                              fmt::format("{} (circuit {})", where, m + 1));
    }
  } catch (const io::detail::FormatError& e) {
    fail(e.what());
  }
}

void Network::reset() {
  for (Circuit& c : circuits_) c.reset();
}

}  // namespace mcnn::cerebellum
