// nnfc's side of the node-mavlink cross-check (tests/oracles/mavlink_oracle.js):
//   mavlink_oracle write DIR: every generated message with known values through nnfc's encoder into
//       DIR/nnfc_frames.bin, the values into DIR/nnfc_values.txt (node-mavlink then checks them);
//   mavlink_oracle read DIR: parses DIR/node_frames.bin (serialized by node-mavlink) with nnfc's parser;
//       each frame's header and fields must equal DIR/node_values.txt, and nnfc re-encoding the
//       decoded message must give node-mavlink's bytes (CRC, truncation, signature included).
// Signed frames both ways use node-mavlink's key for the passphrase "nnfc oracle" (SHA-256 of it): nnfc
// verifies node-mavlink's signatures, node-mavlink verifies nnfc's.
#include <array>
#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "core/sha256.h"
#include "mavlink_test_util.h"

namespace nnfc::mavlink {
namespace {

std::array<uint8_t, Signing::kKeyLength> oracle_key() {
  std::array<uint8_t, Signing::kKeyLength> key{};
  core::Sha256::hash("nnfc oracle", 11, key.data());
  return key;
}

struct Expected {
  std::string name;
  uint32_t msgid = 0;
  int sysid = 0, compid = 0, seq = 0;
  std::string signature;
  std::map<std::string, std::vector<std::string>> fields;
};

int g_errors = 0;
void error(const std::string& s) {
  if (++g_errors <= 40) std::fprintf(stderr, "%s\n", s.c_str());
}

std::string hex(const uint8_t* p, size_t n) {
  std::string s;
  char b[3];
  for (size_t i = 0; i < n; ++i) {
    std::snprintf(b, sizeof b, "%02x", p[i]);
    s += b;
  }
  return s;
}

// One field's value as the tokens of the values file.
template <class T>
std::string token(T v) {
  char b[40];
  if constexpr (std::is_same_v<T, float>)
    std::snprintf(b, sizeof b, "%.9g", static_cast<double>(v));
  else if constexpr (std::is_same_v<T, double>)
    std::snprintf(b, sizeof b, "%.17g", v);
  else if constexpr (std::is_same_v<T, char>)
    std::snprintf(b, sizeof b, "%d", static_cast<unsigned char>(v));
  else if constexpr (std::is_signed_v<T>)
    std::snprintf(b, sizeof b, "%" PRId64, static_cast<int64_t>(v));
  else
    std::snprintf(b, sizeof b, "%" PRIu64, static_cast<uint64_t>(v));
  return b;
}
template <class T>
bool same(T v, const std::string& tok) {
  if constexpr (std::is_same_v<T, float>)
    return static_cast<float>(std::strtod(tok.c_str(), nullptr)) == v;
  else if constexpr (std::is_same_v<T, double>)
    return std::strtod(tok.c_str(), nullptr) == v;
  else if constexpr (std::is_same_v<T, char>)
    return std::strtoll(tok.c_str(), nullptr, 10) == static_cast<unsigned char>(v);
  else if constexpr (std::is_signed_v<T>)
    return std::strtoll(tok.c_str(), nullptr, 10) == static_cast<int64_t>(v);
  else
    return std::strtoull(tok.c_str(), nullptr, 10) == static_cast<uint64_t>(v);
}

struct Printer {
  std::ostream& out;
  template <class T>
  void operator()(const char* name, const T& v) {
    out << name << ' ' << token(v) << '\n';
  }
  template <class T, size_t N>
  void operator()(const char* name, const T (&v)[N]) {
    out << name;
    for (const auto& x : v) out << ' ' << token(x);
    out << '\n';
  }
};

struct Comparer {
  const Expected& e;
  std::string where;
  template <class T>
  void check(const char* name, const T* v, size_t n) {
    const auto it = e.fields.find(name);
    if (it == e.fields.end() || it->second.size() != n) {
      error(where + "." + name + ": missing in the values file or of another length");
      return;
    }
    for (size_t i = 0; i < n; ++i) {
      if (!same(v[i], it->second[i]))
        error(where + "." + name + ": read " + token(v[i]) + ", node-mavlink wrote " + it->second[i]);
    }
  }
  template <class T>
  void operator()(const char* name, const T& v) {
    check(name, &v, 1);
  }
  template <class T, size_t N>
  void operator()(const char* name, const T (&v)[N]) {
    check(name, v, N);
  }
};

std::vector<Expected> read_values(const std::string& path) {
  std::ifstream in(path);
  std::vector<Expected> out;
  Expected cur;
  std::string line;
  bool in_frame = false;  // inside a record "frame" is a field (COMMAND_INT.frame), not a new record
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string key;
    s >> key;
    if (!in_frame && key == "frame") {
      cur = Expected{};
      s >> cur.name >> cur.msgid >> cur.sysid >> cur.compid >> cur.seq >> cur.signature;
      in_frame = true;
    } else if (in_frame && key == "end") {
      out.push_back(cur);
      in_frame = false;
    } else if (!key.empty()) {
      std::vector<std::string> toks;
      for (std::string t; s >> t;) toks.push_back(t);
      cur.fields[key] = toks;
    }
  }
  return out;
}

std::vector<uint8_t> read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Calls f.template operator()<M>() for the generated message with this id.
template <class F>
bool with_message(uint32_t id, F&& f) {
  bool found = false;
  for_each_message_type([&]<class M>() {
    if (M::kId == id) {
      f.template operator()<M>();
      found = true;
    }
  });
  return found;
}

int read(const std::string& dir) {
  const auto expected = read_values(dir + "/node_values.txt");
  const auto bytes = read_file(dir + "/node_frames.bin");
  if (expected.empty() || bytes.empty()) {
    error("no frames from node-mavlink in " + dir);
    return 1;
  }
  Parser parser;
  Signing signing;  // node-mavlink's signatures checked with the key it signed with
  signing.set_key(oracle_key().data());
  parser.set_signing(&signing);
  size_t i = 0, offset = 0, same_bytes = 0, signed_frames = 0, zero_length = 0, verified = 0;
  parser.push(bytes.data(), bytes.size(), [&](const Frame& f) {
    const size_t size = kHeaderLength + f.length + kChecksumLength + (f.is_signed ? kSignatureLength : 0);
    const uint8_t* theirs = bytes.data() + offset;
    offset += size;
    if (i >= expected.size()) {
      error("more frames than node-mavlink wrote");
      return;
    }
    const Expected& e = expected[i];
    const std::string where = "frame " + std::to_string(i++) + " (" + e.name + ")";
    if (f.msgid != e.msgid || f.sysid != e.sysid || f.compid != e.compid || f.seq != e.seq) {
      error(where + ": header differs");
    }
    const std::string sig = f.is_signed ? hex(f.signature, kSignatureLength) : "-";
    if (sig != e.signature) error(where + ": signature " + sig + ", node-mavlink wrote " + e.signature);
    signed_frames += f.is_signed;
    if (f.is_signed && f.signature_check != SignatureCheck::kValid)
      error(where + ": node-mavlink's signature " + to_string(f.signature_check));
    verified += f.signature_check == SignatureCheck::kValid;
    zero_length += f.length == 0;
    const bool known = with_message(f.msgid, [&]<class M>() {
      const M m = f.as<M>();
      m.visit(Comparer{e, where});
      // Re-encoded by nnfc: node-mavlink's bytes (an all-zero payload: MAVLink 2 keeps 1 byte, node 0).
      uint8_t out[kMaxFrameLength];
      const size_t n = encode(out, sizeof out, FrameHeader{f.seq, f.sysid, f.compid, f.compat_flags}, m,
                              f.is_signed ? f.signature : nullptr);
      if (f.length == 0) {
        if (out[1] != 1 || out[kHeaderLength] != 0) error(where + ": an all-zero payload must keep 1 byte");
      } else if (n != size || std::memcmp(out, theirs, n) != 0) {
        error(where + ": nnfc's bytes " + hex(out, n) + "\n  node-mavlink's " + hex(theirs, size));
      } else {
        ++same_bytes;
      }
    });
    if (!known) error(where + ": id not generated");
  });
  if (i != expected.size())
    error("parsed " + std::to_string(i) + " frames, node-mavlink wrote " + std::to_string(expected.size()));
  // Each signed frame with one signature bit flipped, to a fresh record: refused.
  size_t tampered_refused = 0;
  for (size_t at = 0, k = 0; at < bytes.size() && k < expected.size(); ++k) {
    const size_t size =
        kHeaderLength + bytes[at + 1] + kChecksumLength + (bytes[at + 2] & kIncompatSigned ? kSignatureLength : 0);
    if (bytes[at + 2] & kIncompatSigned) {
      std::vector<uint8_t> bad(bytes.begin() + static_cast<std::ptrdiff_t>(at),
                               bytes.begin() + static_cast<std::ptrdiff_t>(at + size));
      bad.back() ^= 0x10;
      Signing fresh;
      fresh.set_key(oracle_key().data());
      Parser p;
      p.set_signing(&fresh);
      p.push(bad.data(), bad.size(),
             [&](const Frame& f) { tampered_refused += f.signature_check == SignatureCheck::kBadSignature; });
    }
    at += size;
  }
  if (tampered_refused != signed_frames) error("a tampered signature was not refused");
  const auto& st = parser.stats();
  if (st.crc_errors || st.unknown_ids || st.bad_flags || st.bytes_dropped || st.lost)
    error("parser counted errors or losses");
  std::printf(
      "nnfc parsed %zu frames of node-mavlink (%zu signed, %zu of them verified, %zu with an empty payload); "
      "%zu re-encoded byte for byte; %zu tampered signatures refused\n",
      i, signed_frames, verified, zero_length, same_bytes, tampered_refused);
  return g_errors ? 1 : 0;
}

struct Writer {
  std::mt19937_64& rng;
  Signing& signing;
  std::ostream& values;
  std::vector<uint8_t>& frames;
  int& seq;
  template <class M>
  void operator()() {
    for (int variant = 0; variant < 4; ++variant) {  // random, zero, random signed, with trailing zeros
      M m;
      m.visit(test::Filler{rng, variant == 1});
      if (variant == 3) {
        uint8_t p[M::kMaxLength];
        m.pack(p);
        for (size_t k = M::kMaxLength / 2; k < M::kMaxLength; ++k) p[k] = 0;
        m = M::unpack(p, M::kMaxLength / 2);
      }
      const uint8_t placeholder[kSignatureLength] = {};
      const FrameHeader h{static_cast<uint8_t>(seq), static_cast<uint8_t>(1 + seq % 250),
                          static_cast<uint8_t>(190 + seq % 7), 0};
      uint8_t out[kMaxFrameLength];
      const size_t n = encode(out, sizeof out, h, m, variant == 2 ? placeholder : nullptr);
      if (variant == 2) signing.sign(out, n);  // node-mavlink checks it with the key
      const uint8_t* sig = out + n - kSignatureLength;
      frames.insert(frames.end(), out, out + n);
      values << "frame " << M::kName << ' ' << M::kId << ' ' << int(h.sysid) << ' ' << int(h.compid) << ' '
             << int(h.seq) << ' ' << (variant == 2 ? hex(sig, kSignatureLength) : "-") << '\n';
      m.visit(Printer{values});
      values << "end\n";
      seq = (seq + 1) % 256;
    }
  }
};

int write(const std::string& dir) {
  std::mt19937_64 rng(2024);
  std::ofstream values(dir + "/nnfc_values.txt");
  std::vector<uint8_t> frames;
  int seq = 0;
  Signing signing;
  signing.set_key(oracle_key().data());
  signing.advance(28399680000000);  // 2024-01-01 in 10 us since 2015: the same bytes on every run
  for_each_message_type(Writer{rng, signing, values, frames, seq});
  std::ofstream(dir + "/nnfc_frames.bin", std::ios::binary)
      .write(reinterpret_cast<const char*>(frames.data()), static_cast<std::streamsize>(frames.size()));
  std::printf("nnfc wrote %d frames of %zu messages\n", 4 * static_cast<int>(kMessageCount), kMessageCount);
  return values.good() ? 0 : 1;
}

}  // namespace
}  // namespace nnfc::mavlink

int main(int argc, char** argv) {
  const std::string mode = argc == 3 ? argv[1] : "";
  if (mode == "write") return nnfc::mavlink::write(argv[2]);
  if (mode == "read") return nnfc::mavlink::read(argv[2]);
  std::fprintf(stderr, "usage: mavlink_oracle write|read DIR\n");
  return 2;
}
