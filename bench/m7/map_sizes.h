// Sizes of an image's parts from a GNU ld map file (-Wl,-Map): every input section of the memory map
// is attributed to a part by its object file or section name, and counted as flash (code, constants,
// .data's load image) and/or RAM (.data, .bss, .big, .stack). Host code (nnfc bench m7, its test).
#pragma once
#include <algorithm>
#include <cstdint>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace nnfc::bench::m7 {

struct InputSection {
  std::string output;  // output section: .text, .data, .bss, ...
  std::string name;    // input section: .text._ZN..., .bss.nnfc_policy_arena, *fill*
  std::string file;    // object or archive(member); empty for fill
  uint64_t address = 0;
  uint64_t size = 0;
};

struct PartSize {
  uint64_t flash = 0;
  uint64_t ram = 0;
};

// Output sections that occupy flash, RAM, or both (.data: RAM, with its initial values in flash).
inline bool in_flash(const std::string& out) {
  return out == ".isr_vector" || out == ".text" || out == ".ARM.extab" || out == ".ARM.exidx" ||
         out == ".preinit_array" || out == ".init_array" || out == ".data";
}
inline bool in_ram(const std::string& out) {
  return out == ".data" || out == ".bss" || out == ".big" || out == ".stack";
}

// Parses the "Linker script and memory map" part of a map file (throws std::runtime_error naming the
// file when there is none).
inline std::vector<InputSection> parse_map(std::istream& in, const std::string& what) {
  std::vector<InputSection> out;
  std::string line, current, pending;  // pending: an input section name whose numbers are on the next line
  bool in_map = false;
  auto hex = [](const std::string& s, uint64_t& v) {
    if (s.size() < 3 || s[0] != '0' || s[1] != 'x') return false;
    v = std::stoull(s.substr(2), nullptr, 16);
    return true;
  };
  while (std::getline(in, line)) {
    if (!in_map) {
      in_map = line.rfind("Linker script and memory map", 0) == 0;
      continue;
    }
    if (line.empty()) continue;
    if (line.rfind("Cross Reference Table", 0) == 0) break;
    std::istringstream ls(line);
    std::vector<std::string> tok;
    for (std::string t; ls >> t;) tok.push_back(t);
    if (tok.empty()) continue;
    if (line[0] == '.' || (line[0] != ' ' && line[0] != '*' && tok[0][0] == '.')) {  // output section
      current = tok[0];
      pending.clear();
      continue;
    }
    if (line[0] != ' ') continue;
    uint64_t addr = 0, size = 0;
    if (tok[0] == "*fill*" && tok.size() >= 3 && hex(tok[1], addr) && hex(tok[2], size)) {
      out.push_back({current, "*fill*", "", addr, size});
      pending.clear();
      continue;
    }
    if (line.size() > 1 && line[1] == '.') {  // " .name [addr size file]"
      if (tok.size() >= 4 && hex(tok[1], addr) && hex(tok[2], size)) {
        out.push_back({current, tok[0], tok[3], addr, size});
        pending.clear();
      } else if (tok.size() == 1) {
        pending = tok[0];
      }
      continue;
    }
    if (!pending.empty() && tok.size() >= 3 && hex(tok[0], addr) && hex(tok[1], size)) {
      out.push_back({current, pending, tok[2], addr, size});
      pending.clear();
      continue;
    }
    pending.clear();  // symbol lines, assignments, *(pattern) lines
  }
  if (!in_map) throw std::runtime_error(what + ": not a GNU ld map file (no 'Linker script and memory map')");
  return out;
}

inline std::vector<InputSection> parse_map_file(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot open map file");
  return parse_map(f, path);
}

// Sums sizes per part; classify(section) names the part (fill goes to the part of the section before
// it in the same output section, i.e. the alignment padding it needed).
inline std::map<std::string, PartSize> sizes_by_part(const std::vector<InputSection>& sections,
                                                     const std::function<std::string(const InputSection&)>& classify) {
  std::map<std::string, PartSize> parts;
  std::string last_part, last_output;
  uint64_t end = 0;  // highest address covered so far in this output section
  for (const auto& s : sections) {
    // Merged string sections (.str1.1) are listed at their original size but overlap the one before
    // them: count only the bytes not covered yet.
    if (s.output != last_output) end = 0;
    const uint64_t from = std::max(s.address, end), to = s.address + s.size;
    const uint64_t size = to > from ? to - from : 0;
    end = std::max(end, to);
    std::string part;
    if (s.name == "*fill*") {
      part = (s.output == last_output && !last_part.empty()) ? last_part : "padding";
      if (s.output == ".stack") part = "stack";
    } else {
      part = classify(s);
    }
    if (in_flash(s.output)) parts[part].flash += size;
    if (in_ram(s.output)) parts[part].ram += size;
    last_part = part;
    last_output = s.output;
  }
  return parts;
}

}  // namespace nnfc::bench::m7
