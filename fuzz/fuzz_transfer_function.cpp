// parseTransferFunction on arbitrary text: it may throw, it must not crash, leak or hit UB, and a
// function it accepts must survive format/parse and lookups.
#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>

#include "io/transfer_function_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    corridor::TransferFunction tf = corridor::parseTransferFunction(text);
    corridor::TransferFunction again = corridor::parseTransferFunction(corridor::formatTransferFunction(tf));
    (void)again.opacityAt(-1000);
    (void)tf.colourAt(0);
    (void)tf.shifted(100).opacityAt(50);
  } catch (const std::exception&) {
  }
  return 0;
}
