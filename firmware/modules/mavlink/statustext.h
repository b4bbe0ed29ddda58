// STATUSTEXT as PX4 sends it: a text cut into 50-character chunks, one message each.
#pragma once
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "modules/mavlink/messages.h"

namespace nnfc::mavlink {

// A text as STATUSTEXT messages (50 characters a chunk; a longer text gets a nonzero id, *id advanced):
// calls send(msg::Statustext) for each chunk. The link and the HIL port both send their texts this way.
template <class Send>
void send_statustext_chunks(uint8_t severity, const char* text, uint16_t* id, Send&& send) {
  msg::Statustext s;
  constexpr size_t kChunk = sizeof s.text;
  static_assert(kChunk == 50, "STATUSTEXT.text: 50 characters a chunk");
  const size_t len = strlen(text);
  s.severity = severity;
  s.id = 0;
  if (len > kChunk) {
    if (++*id == 0) *id = 1;
    s.id = *id;
  }
  for (size_t off = 0, seq = 0; off < len || off == 0; off += kChunk, ++seq) {
    const size_t n = len - off < kChunk ? len - off : kChunk;
    memset(s.text, 0, sizeof s.text);
    memcpy(s.text, text + off, n);
    s.chunk_seq = static_cast<uint8_t>(seq);
    send(s);
    if (len == 0) break;
  }
}

}  // namespace nnfc::mavlink
