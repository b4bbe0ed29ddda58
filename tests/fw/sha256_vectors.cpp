// Writes SHA-256 digests of deterministic inputs, "LENGTH WHOLE CHUNKED" per line (hex; CHUNKED fed
// to update() in pieces of 1, 63, 64 and 65 bytes in turn), for tests/oracles/sha256_check.js to compare
// with Node's crypto: core/sha256 against an independent implementation.
//   sha256_vectors OUT_FILE
#include <cstdio>
#include <vector>

#include "core/sha256.h"

namespace {
void hex(FILE* f, const uint8_t d[nnfc::core::Sha256::kDigestBytes]) {
  for (size_t i = 0; i < nnfc::core::Sha256::kDigestBytes; ++i) std::fprintf(f, "%02x", d[i]);
}
}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: sha256_vectors OUT_FILE\n");
    return 2;
  }
  FILE* f = std::fopen(argv[1], "w");
  if (!f) {
    std::fprintf(stderr, "sha256_vectors: cannot write %s\n", argv[1]);
    return 1;
  }
  std::vector<size_t> lengths;
  for (size_t n = 0; n <= 130; ++n) lengths.push_back(n);  // every padding case around one and two blocks
  for (size_t n : {447u, 448u, 512u, 1000u, 15312u, 65536u, 1000003u}) lengths.push_back(n);
  for (size_t n : lengths) {
    std::vector<uint8_t> in(n);
    for (size_t i = 0; i < n; ++i) in[i] = static_cast<uint8_t>(i * 131 + n * 7);  // sha256_check.js: the same
    uint8_t whole[nnfc::core::Sha256::kDigestBytes], chunked[nnfc::core::Sha256::kDigestBytes];
    nnfc::core::Sha256::hash(in.data(), n, whole);
    nnfc::core::Sha256 s;
    static constexpr size_t kPieces[] = {1, 63, 64, 65};
    for (size_t off = 0, k = 0; off < n; ++k) {
      const size_t m = kPieces[k % 4] < n - off ? kPieces[k % 4] : n - off;
      s.update(in.data() + off, m);
      off += m;
    }
    s.final(chunked);
    std::fprintf(f, "%zu ", n);
    hex(f, whole);
    std::fprintf(f, " ");
    hex(f, chunked);
    std::fprintf(f, "\n");
  }
  return std::fclose(f) == 0 ? 0 : 1;
}
