// Tiny JSON text helpers for what export writes (metadata, `--json` output).
#pragma once
#include <string>
#include <string_view>

namespace nnfc::exporter {

std::string json_string(std::string_view s);  // quoted and escaped
std::string json_number(double v);            // shortest text that reads back to the same double

}  // namespace nnfc::exporter
