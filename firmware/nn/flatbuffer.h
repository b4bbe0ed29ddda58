// Bounds-checked reading of FlatBuffers tables, vectors and strings (internal to nn/).
// Every access checks offsets, sizes and alignment against the file, so any byte string can be
// walked safely: a bad reference yields kTruncated (points past the end) or kMalformed.
#pragma once
#include <stdint.h>
#include <string.h>

#include "nn/status.h"
#include "nn/text.h"

namespace nnfc::nn::fb {

inline uint16_t rd16(const uint8_t* p) {
  uint16_t v;
  memcpy(&v, p, 2);
  return v;
}
inline uint32_t rd32(const uint8_t* p) {
  uint32_t v;
  memcpy(&v, p, 4);
  return v;
}
inline uint64_t rd64(const uint8_t* p) {
  uint64_t v;
  memcpy(&v, p, 8);
  return v;
}

struct Table {
  uint32_t pos = 0;  // table start (its soffset to the vtable)
  uint32_t vt = 0;   // vtable start
  uint16_t vt_size = 0;
  uint16_t t_size = 0;
};

struct Vec {
  uint32_t data = 0;  // first element
  uint32_t len = 0;   // element count (0 when absent)
  bool present = false;
};

class Reader {
 public:
  Reader(const uint8_t* p, uint32_t n, Error* err) : p_(p), n_(n), err_(err) {}
  const uint8_t* bytes() const { return p_; }
  uint32_t size() const { return n_; }

  Msg fail(Status s) { return Msg(err_, s); }

  bool table_at(uint32_t pos, Table* t, const char* what);

  // Absolute position of field `id` (size bytes), 0 when absent.
  bool field(const Table& t, int id, uint32_t size, uint32_t* out, const char* what);

  template <typename T>
  bool scalar(const Table& t, int id, T def, T* v, const char* what) {
    uint32_t at;
    if (!field(t, id, sizeof(T), &at, what)) return false;
    if (at == 0) {
      *v = def;
      return true;
    }
    memcpy(v, p_ + at, sizeof(T));
    return true;
  }

  // bool fields: any non-zero byte is true (a raw load of other values into bool is undefined).
  bool flag(const Table& t, int id, bool* v, const char* what);

  // Follows the uoffset in field `id`; *target = 0 when the field is absent.
  bool ref(const Table& t, int id, uint32_t* target, const char* what);

  bool follow(uint32_t at, uint32_t* target, const char* what);

  bool vec_at(uint32_t pos, uint32_t elem, Vec* v, const char* what);

  bool vec(const Table& t, int id, uint32_t elem, Vec* v, const char* what);

  // A string field: NUL-terminated in the file; *s = "" when absent.
  bool str(const Table& t, int id, const char** s, const char* what);

  // Element i of a vector of tables.
  bool elem_table(const Vec& v, uint32_t i, Table* t, const char* what);

  // A sub-table field; present=false when absent.
  bool sub_table(const Table& t, int id, Table* out, bool* present, const char* what);

  int32_t i32_at(const Vec& v, uint32_t i) const { return int32_t(rd32(p_ + v.data + 4 * i)); }
  uint32_t u32_at(const Vec& v, uint32_t i) const { return rd32(p_ + v.data + 4 * i); }

 private:
  const uint8_t* p_;
  uint32_t n_;
  Error* err_;
};

}  // namespace nnfc::nn::fb
