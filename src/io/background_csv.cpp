#include "io/background_csv.hpp"

#include <algorithm>
#include <stdexcept>
#include <utility>

namespace bipedsim {

// The thread touches writer_ only for a block handed over, after the header is written here.
BackgroundCsvWriter::BackgroundCsvWriter(std::filesystem::path path,
                                         const std::vector<std::string>& header)
    : writer_(std::move(path)),
      rows_(std::max<std::size_t>(header.size(), 1),
            [this](std::span<const double> values) { writer_.row(values); }) {
  if (header.empty()) throw std::invalid_argument("a CSV log needs at least one column");
  writer_.header(header);
}

void BackgroundCsvWriter::commit() {
  rows_.finish();
  writer_.commit();
}

}  // namespace bipedsim
