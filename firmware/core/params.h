// Parameters: named, typed (float or int32, as PX4), each with default, minimum and maximum; settable by
// name at run time, refused with a reason when out of range. Each module defines a constexpr table of
// ParamDef beside its code and adds it to the board's Params store at init; PX4's names where PX4 has
// the same parameter (at most 16 characters).
#pragma once
#include <stdint.h>

namespace nnfc::core {

enum class ParamType : uint8_t { Float, Int32 };

// A parameter's one-line description is read on the host only (`nnfc params`, the docs; MAVLink's
// parameter protocol and the ULog carry names and values): the Cortex-M7 build sets
// NNFC_PARAM_DESCRIPTIONS 0 and keeps the tables without them (1.1 KB of the neural module's flash).
#ifndef NNFC_PARAM_DESCRIPTIONS
#define NNFC_PARAM_DESCRIPTIONS 1
#endif
#if NNFC_PARAM_DESCRIPTIONS
#define NNFC_PARAM_TEXT(text) text
#else
#define NNFC_PARAM_TEXT(text) ""
#endif

struct ParamDef {
  const char* name;
  ParamType type;
  float def;
  float min;
  float max;
  const char* unit;         // "m/s", "1/s", "" ...
  const char* description;  // one line, NNFC_PARAM_TEXT("...") ("" on the target)
};

enum class ParamResult : uint8_t {
  Ok,
  UnknownName,
  OutOfRange,  // value outside [min, max]
  NotInteger,  // an Int32 parameter given a fractional value
  NotFinite,
  Full,          // add(): the store has no room for the table
  Duplicate,     // add(): a name already defined differently
  BadDefinition  // add(): default outside [min, max], or a bad name
};
const char* to_string(ParamResult r);

class Params {
 public:
  static constexpr int kCapacity = 192;
  static constexpr int kMaxNameLength = 16;

  // Adds a table (kept by pointer: pass static storage). A name already present with the same type,
  // default and range is shared (e.g. THR_MDL_FAC used by two modules); any other clash is refused.
  ParamResult add(const ParamDef* defs, int count);
  template <int N>
  ParamResult add(const ParamDef (&defs)[N]) {
    return add(defs, N);
  }

  int find(const char* name) const;  // index or -1
  int count() const { return count_; }
  const ParamDef& def(int index) const { return *defs_[index]; }

  ParamResult set(const char* name, float value);
  ParamResult set(int index, float value);
  // Float value of any parameter (int32 ones converted).
  float get(int index) const { return values_[index]; }
  int32_t get_int(int index) const { return static_cast<int32_t>(values_[index]); }
  bool is_default(int index) const { return values_[index] == defs_[index]->def; }
  void reset_to_defaults();

  // Incremented on every accepted set(): modules re-read their values when it changed.
  uint32_t generation() const { return generation_; }

 private:
  const ParamDef* defs_[kCapacity] = {};
  float values_[kCapacity] = {};
  int count_ = 0;
  uint32_t generation_ = 1;
};

}  // namespace nnfc::core
