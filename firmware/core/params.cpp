#include "core/params.h"

#include <math.h>
#include <string.h>

namespace nnfc::core {

const char* to_string(ParamResult r) {
  switch (r) {
    case ParamResult::Ok:
      return "ok";
    case ParamResult::UnknownName:
      return "unknown parameter";
    case ParamResult::OutOfRange:
      return "value out of range";
    case ParamResult::NotInteger:
      return "integer parameter given a fractional value";
    case ParamResult::NotFinite:
      return "value is not a finite number";
    case ParamResult::Full:
      return "parameter store full";
    case ParamResult::Duplicate:
      return "parameter defined twice with different definitions";
    case ParamResult::BadDefinition:
      return "bad parameter definition";
  }
  return "?";
}

namespace {
bool good_name(const char* s) {
  if (!s || !*s) return false;
  int n = 0;
  for (; *s; ++s, ++n) {
    char c = *s;
    if (!((c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_')) return false;
  }
  return n <= Params::kMaxNameLength;
}
bool same(const ParamDef& a, const ParamDef& b) {
  return a.type == b.type && a.def == b.def && a.min == b.min && a.max == b.max;
}
}  // namespace

ParamResult Params::add(const ParamDef* defs, int n) {
  int fresh = 0;
  for (int i = 0; i < n; ++i) {
    const ParamDef& d = defs[i];
    if (!good_name(d.name) || !(d.min <= d.def && d.def <= d.max)) return ParamResult::BadDefinition;
    if (d.type == ParamType::Int32 && (d.def != floorf(d.def))) return ParamResult::BadDefinition;
    int existing = find(d.name);
    if (existing >= 0 && !same(*defs_[existing], d)) return ParamResult::Duplicate;
    if (existing < 0) ++fresh;
  }
  if (count_ + fresh > kCapacity) return ParamResult::Full;
  for (int i = 0; i < n; ++i) {
    if (find(defs[i].name) >= 0) continue;
    defs_[count_] = &defs[i];
    values_[count_] = defs[i].def;
    ++count_;
  }
  ++generation_;
  return ParamResult::Ok;
}

int Params::find(const char* name) const {
  if (!name) return -1;
  for (int i = 0; i < count_; ++i)
    if (strcmp(defs_[i]->name, name) == 0) return i;
  return -1;
}

ParamResult Params::set(const char* name, float value) {
  int i = find(name);
  if (i < 0) return ParamResult::UnknownName;
  return set(i, value);
}

ParamResult Params::set(int i, float value) {
  if (i < 0 || i >= count_) return ParamResult::UnknownName;
  const ParamDef& d = *defs_[i];
  if (!isfinite(value)) return ParamResult::NotFinite;
  if (d.type == ParamType::Int32 && value != floorf(value)) return ParamResult::NotInteger;
  if (value < d.min || value > d.max) return ParamResult::OutOfRange;
  if (values_[i] != value) {
    values_[i] = value;
    ++generation_;
  }
  return ParamResult::Ok;
}

void Params::reset_to_defaults() {
  for (int i = 0; i < count_; ++i) values_[i] = defs_[i]->def;
  ++generation_;
}

}  // namespace nnfc::core
