// How a message struct is described to the ULog writer: one entry per member (name, type, array count,
// byte offset), in member order. The writer turns this into a ULog format ('F') and logs the struct's
// bytes as they are, so the holes the compiler leaves between members become "_paddingN" fields and the
// trailing padding is not logged (the way PX4 logs its uORB structs).
#pragma once
#include <stddef.h>
#include <stdint.h>

#include <type_traits>

namespace nnfc::logger {

enum class FieldType : uint8_t { Int8, UInt8, Int16, UInt16, Int32, UInt32, Int64, UInt64, Float, Double, Bool, Char };

constexpr const char* ulog_type_name(FieldType t) {
  switch (t) {
    case FieldType::Int8: return "int8_t";
    case FieldType::UInt8: return "uint8_t";
    case FieldType::Int16: return "int16_t";
    case FieldType::UInt16: return "uint16_t";
    case FieldType::Int32: return "int32_t";
    case FieldType::UInt32: return "uint32_t";
    case FieldType::Int64: return "int64_t";
    case FieldType::UInt64: return "uint64_t";
    case FieldType::Float: return "float";
    case FieldType::Double: return "double";
    case FieldType::Bool: return "bool";
    case FieldType::Char: return "char";
  }
  return "";
}

constexpr uint32_t field_type_size(FieldType t) {
  switch (t) {
    case FieldType::Int8: case FieldType::UInt8: case FieldType::Bool: case FieldType::Char: return 1;
    case FieldType::Int16: case FieldType::UInt16: return 2;
    case FieldType::Int32: case FieldType::UInt32: case FieldType::Float: return 4;
    case FieldType::Int64: case FieldType::UInt64: case FieldType::Double: return 8;
  }
  return 0;
}

struct Field {
  const char* name;
  FieldType type;
  uint16_t count;   // 1 for a scalar, N for an array member T[N]
  uint16_t offset;  // offsetof(Struct, member)
  constexpr uint32_t size() const { return field_type_size(type) * count; }
};

// One loggable message type. `fields` in member order; the first must be `uint64_t timestamp` (microseconds),
// which every ULog reader expects.
struct MessageFormat {
  const char* name;  // ULog format and topic name, e.g. "vehicle_attitude"
  const Field* fields;
  uint16_t field_count;
  uint16_t struct_size;  // sizeof(Struct)
};

namespace detail {
template <class T> constexpr FieldType scalar_field_type() {
  using U = std::remove_cv_t<T>;
  if constexpr (std::is_same_v<U, bool>) return FieldType::Bool;
  else if constexpr (std::is_same_v<U, char>) return FieldType::Char;
  else if constexpr (std::is_same_v<U, float>) return FieldType::Float;
  else if constexpr (std::is_same_v<U, double>) return FieldType::Double;
  else if constexpr (std::is_enum_v<U>) return scalar_field_type<std::underlying_type_t<U>>();
  else {
    static_assert(std::is_integral_v<U> && sizeof(U) <= 8, "ULog field: unsupported member type");
    if constexpr (sizeof(U) == 1) return std::is_signed_v<U> ? FieldType::Int8 : FieldType::UInt8;
    else if constexpr (sizeof(U) == 2) return std::is_signed_v<U> ? FieldType::Int16 : FieldType::UInt16;
    else if constexpr (sizeof(U) == 4) return std::is_signed_v<U> ? FieldType::Int32 : FieldType::UInt32;
    else return std::is_signed_v<U> ? FieldType::Int64 : FieldType::UInt64;
  }
}
template <class M> constexpr Field make_field(const char* name, size_t offset) {
  static_assert(std::rank_v<M> <= 1, "ULog field: only one-dimensional arrays");
  using E = std::remove_extent_t<M>;
  return Field{name, scalar_field_type<E>(), static_cast<uint16_t>(std::rank_v<M> == 1 ? std::extent_v<M> : 1),
               static_cast<uint16_t>(offset)};
}
}  // namespace detail

// NNFC_ULOG_FIELD(vehicle_attitude_s, q) -> {"q", Float, 4, offsetof(vehicle_attitude_s, q)}
#define NNFC_ULOG_FIELD(Struct, member) \
  ::nnfc::logger::detail::make_field<decltype(Struct::member)>(#member, offsetof(Struct, member))

enum class FormatError : uint8_t {
  None,
  EmptyName,
  NoFields,
  FirstFieldNotTimestamp,  // must be `uint64_t timestamp` at offset 0
  FieldsOutOfOrder,        // overlapping or not in member order
  FieldPastStructEnd,
  BadFieldName,
};

namespace detail {
constexpr bool valid_name(const char* s) {
  if (s == nullptr || *s == '\0') return false;
  for (; *s; ++s) {
    char c = *s;
    bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
    if (!ok) return false;
  }
  return true;
}
constexpr bool str_eq(const char* a, const char* b) {
  while (*a && *a == *b) ++a, ++b;
  return *a == *b;
}
}  // namespace detail

// constexpr, so a message's table can be checked with static_assert where it is defined.
constexpr FormatError check_format(const MessageFormat& f) {
  if (!detail::valid_name(f.name)) return FormatError::EmptyName;
  if (f.field_count == 0 || f.fields == nullptr) return FormatError::NoFields;
  const Field& t = f.fields[0];
  if (!detail::str_eq(t.name, "timestamp") || t.type != FieldType::UInt64 || t.count != 1 || t.offset != 0)
    return FormatError::FirstFieldNotTimestamp;
  uint32_t end = 0;
  for (uint16_t i = 0; i < f.field_count; ++i) {
    const Field& fd = f.fields[i];
    if (!detail::valid_name(fd.name) || fd.name[0] == '_' || fd.count == 0) return FormatError::BadFieldName;
    if (fd.offset < end) return FormatError::FieldsOutOfOrder;
    end = fd.offset + fd.size();
    if (end > f.struct_size) return FormatError::FieldPastStructEnd;
  }
  return FormatError::None;
}

// Bytes of a struct that are logged: up to the end of its last member (trailing padding dropped).
constexpr uint32_t logged_size(const MessageFormat& f) {
  if (f.field_count == 0) return 0;
  const Field& last = f.fields[f.field_count - 1];
  return last.offset + last.size();
}

// Sum of member sizes: with logged_size() it tells whether a table covers every member of its struct
// (a table that misses a member leaves a hole no alignment explains; see logged_topics.h).
constexpr uint32_t fields_size(const MessageFormat& f) {
  uint32_t s = 0;
  for (uint16_t i = 0; i < f.field_count; ++i) s += f.fields[i].size();
  return s;
}

template <class S, size_t N>
constexpr MessageFormat make_format(const char* name, const Field (&fields)[N]) {
  static_assert(std::is_standard_layout_v<S> && std::is_trivially_copyable_v<S>, "ULog: plain structs only");
  return MessageFormat{name, fields, static_cast<uint16_t>(N), static_cast<uint16_t>(sizeof(S))};
}

}  // namespace nnfc::logger
