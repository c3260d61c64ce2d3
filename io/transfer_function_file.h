#pragma once
// Transfer-function files: one control point "HU opacity r g b" per line, '#' starts a comment
// (opacity per mm and colour components in [0, 1], HU in the int16 range; see renderer/transfer_function.h).
#include <string>

#include "renderer/transfer_function.h"

namespace corridor {

// Throws std::runtime_error naming the line ("line N: ...") on malformed input, and when there is no
// control point or more than 100000.
TransferFunction parseTransferFunction(const std::string& text);
// parseTransferFunction on a regular file of at most 16 MiB; errors start with "<path>: ".
TransferFunction loadTransferFunction(const std::string& path);
// The text parseTransferFunction reads back to the same points.
std::string formatTransferFunction(const TransferFunction& tf);

}  // namespace corridor
