// Fuzzes the numeric-table reader (io/numeric_table.hpp: whitespace-separated numbers, `mcnn learn`)
// and the CSV reader (io/csv_table.hpp: a header row, `mcnn replay`). Both read files: the input is
// written to a temporary file of this process first.
#include "fuzz_input.hpp"

#include "mcnn/io/csv_table.hpp"
#include "mcnn/io/numeric_table.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path =
      (std::filesystem::temp_directory_path() / ("mcnn_fuzz_table_" + std::to_string(::getpid()))).string();
  {
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    f.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  mcnn::fuzz::refusing([&] { (void)mcnn::io::read_numeric_table(path); });
  return mcnn::fuzz::refusing([&] { (void)mcnn::io::read_csv_table(path); });
}
