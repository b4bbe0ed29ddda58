// What the ULog writer needs on top of the message field tables (core/msg_format.h, one per topic in
// firmware/msg): the ULog type names and a check of a table. The writer logs a struct's bytes as they
// are, so the holes the compiler leaves between members become "_paddingN" fields in the ULog format and
// the trailing padding is not logged (the way PX4 logs its uORB structs).
#pragma once
#include <stddef.h>
#include <stdint.h>

#include "core/msg_format.h"

namespace nnfc::logger {

using core::Field;
using core::field_type_size;
using core::FieldType;
using core::MessageFormat;

constexpr const char* ulog_type_name(FieldType t) {
  switch (t) {
    case FieldType::Int8:
      return "int8_t";
    case FieldType::UInt8:
      return "uint8_t";
    case FieldType::Int16:
      return "int16_t";
    case FieldType::UInt16:
      return "uint16_t";
    case FieldType::Int32:
      return "int32_t";
    case FieldType::UInt32:
      return "uint32_t";
    case FieldType::Int64:
      return "int64_t";
    case FieldType::UInt64:
      return "uint64_t";
    case FieldType::Float:
      return "float";
    case FieldType::Double:
      return "double";
    case FieldType::Bool:
      return "bool";
    case FieldType::Char:
      return "char";
  }
  return "";
}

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

}  // namespace nnfc::logger
