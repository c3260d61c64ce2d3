// TransferFunction::parse on arbitrary text: it may throw, it must not crash, leak or hit UB, and a
// function it accepts must survive serialize/parse and lookups.
#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>

#include "renderer/transfer_function.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    corridor::TransferFunction tf = corridor::TransferFunction::parse(text);
    corridor::TransferFunction again = corridor::TransferFunction::parse(tf.serialize());
    (void)again.opacityAt(-1000);
    (void)tf.colourAt(0);
    (void)tf.shifted(100).opacityAt(50);
  } catch (const std::exception&) {
  }
  return 0;
}
