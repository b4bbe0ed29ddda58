// Out-of-line bodies of fb::Reader (one copy of each check, not one per call site).
#include "nn/flatbuffer.h"

namespace nnfc::nn::fb {

bool Reader::table_at(uint32_t pos, Table* t, const char* what) {
  if (pos % 4 != 0) return fail(Status::kMalformed).s(what).s(" table misaligned at ").u(pos), false;
  if (uint64_t(pos) + 4 > n_)
    return fail(Status::kTruncated).s(what).s(" table at ").u(pos).s(" past end of file"), false;
  int32_t soff = int32_t(rd32(p_ + pos));
  int64_t vt = int64_t(pos) - soff;
  if (vt < 0 || vt % 2 != 0) return fail(Status::kMalformed).s(what).s(" vtable offset invalid"), false;
  if (vt + 4 > int64_t(n_)) return fail(Status::kTruncated).s(what).s(" vtable past end of file"), false;
  t->pos = pos;
  t->vt = uint32_t(vt);
  t->vt_size = rd16(p_ + vt);
  t->t_size = rd16(p_ + vt + 2);
  if (t->vt_size < 4 || t->vt_size % 2 != 0 || t->t_size < 4)
    return fail(Status::kMalformed).s(what).s(" vtable sizes invalid"), false;
  if (vt + t->vt_size > int64_t(n_)) return fail(Status::kTruncated).s(what).s(" vtable past end of file"), false;
  if (uint64_t(pos) + t->t_size > n_) return fail(Status::kTruncated).s(what).s(" table past end of file"), false;
  return true;
}

bool Reader::field(const Table& t, int id, uint32_t size, uint32_t* out, const char* what) {
  *out = 0;
  uint32_t vo = 4 + 2 * uint32_t(id);
  if (vo + 2 > t.vt_size) return true;
  uint16_t off = rd16(p_ + t.vt + vo);
  if (off == 0) return true;
  if (uint32_t(off) + size > t.t_size)
    return fail(Status::kMalformed).s(what).s(": field ").i(id).s(" outside its table"), false;
  uint32_t abs = t.pos + off;
  if (abs % (size > 4 ? 4 : size) != 0)
    return fail(Status::kMalformed).s(what).s(": field ").i(id).s(" misaligned"), false;
  *out = abs;
  return true;
}

bool Reader::flag(const Table& t, int id, bool* v, const char* what) {
  uint8_t b = 0;
  if (!scalar<uint8_t>(t, id, 0, &b, what)) return false;
  *v = b != 0;
  return true;
}

bool Reader::ref(const Table& t, int id, uint32_t* target, const char* what) {
  uint32_t at;
  if (!field(t, id, 4, &at, what)) return false;
  if (at == 0) {
    *target = 0;
    return true;
  }
  return follow(at, target, what);
}

bool Reader::follow(uint32_t at, uint32_t* target, const char* what) {
  uint64_t tgt = uint64_t(at) + rd32(p_ + at);
  if (tgt == at) return fail(Status::kMalformed).s(what).s(": zero offset"), false;
  if (tgt >= n_) return fail(Status::kTruncated).s(what).s(": offset past end of file"), false;
  *target = uint32_t(tgt);
  return true;
}

bool Reader::vec_at(uint32_t pos, uint32_t elem, Vec* v, const char* what) {
  if (pos % 4 != 0) return fail(Status::kMalformed).s(what).s(": vector misaligned"), false;
  if (uint64_t(pos) + 4 > n_) return fail(Status::kTruncated).s(what).s(": vector past end of file"), false;
  uint32_t len = rd32(p_ + pos);
  uint32_t data = pos + 4;
  if (uint64_t(len) * elem > n_ - data)
    return fail(Status::kTruncated).s(what).s(": vector of ").u(len).s(" past end of file"), false;
  if (elem == 8 && data % 8 != 0) return fail(Status::kMalformed).s(what).s(": vector misaligned"), false;
  v->data = data;
  v->len = len;
  v->present = true;
  return true;
}

bool Reader::vec(const Table& t, int id, uint32_t elem, Vec* v, const char* what) {
  *v = Vec{};
  uint32_t tgt;
  if (!ref(t, id, &tgt, what)) return false;
  if (tgt == 0) return true;
  return vec_at(tgt, elem, v, what);
}

bool Reader::str(const Table& t, int id, const char** s, const char* what) {
  *s = "";
  Vec v;
  if (!vec(t, id, 1, &v, what)) return false;
  if (!v.present) return true;
  if (uint64_t(v.data) + v.len >= n_) return fail(Status::kTruncated).s(what).s(": string past end of file"), false;
  if (p_[v.data + v.len] != 0) return fail(Status::kMalformed).s(what).s(": string not terminated"), false;
  *s = reinterpret_cast<const char*>(p_ + v.data);
  return true;
}

bool Reader::elem_table(const Vec& v, uint32_t i, Table* t, const char* what) {
  uint32_t tgt;
  if (!follow(v.data + 4 * i, &tgt, what)) return false;
  return table_at(tgt, t, what);
}

bool Reader::sub_table(const Table& t, int id, Table* out, bool* present, const char* what) {
  uint32_t tgt;
  *present = false;
  if (!ref(t, id, &tgt, what)) return false;
  if (tgt == 0) return true;
  *present = true;
  return table_at(tgt, out, what);
}

}  // namespace nnfc::nn::fb
