// How a message struct describes itself: one entry per member (name, type, array count, byte offset),
// in member order, so tools (the ULog logger, CSV writers, `nnfc` inspectors) enumerate a topic's fields
// without a hand-written copy. Every message header in firmware/msg/ defines its table with
// NNFC_MSG_FIELD and registers it with NNFC_MSG_FORMAT; msg::format_of<T>() then returns it.
#pragma once
#include <stddef.h>
#include <stdint.h>

#include <type_traits>

namespace nnfc::core {

enum class FieldType : uint8_t { Int8, UInt8, Int16, UInt16, Int32, UInt32, Int64, UInt64, Float, Double, Bool, Char };

constexpr uint32_t field_type_size(FieldType t) {
  switch (t) {
    case FieldType::Int8:
    case FieldType::UInt8:
    case FieldType::Bool:
    case FieldType::Char:
      return 1;
    case FieldType::Int16:
    case FieldType::UInt16:
      return 2;
    case FieldType::Int32:
    case FieldType::UInt32:
    case FieldType::Float:
      return 4;
    case FieldType::Int64:
    case FieldType::UInt64:
    case FieldType::Double:
      return 8;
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

// One message type: its topic name (also the ULog format name) and its fields in member order. The first
// field is always `uint64_t timestamp` (microseconds, the clock of the board that published it).
struct MessageFormat {
  const char* name;
  const Field* fields;
  uint16_t field_count;
  uint16_t struct_size;  // sizeof(Struct)
};

namespace detail {
template <class T>
constexpr FieldType scalar_field_type() {
  using U = std::remove_cv_t<T>;
  if constexpr (std::is_same_v<U, bool>)
    return FieldType::Bool;
  else if constexpr (std::is_same_v<U, char>)
    return FieldType::Char;
  else if constexpr (std::is_same_v<U, float>)
    return FieldType::Float;
  else if constexpr (std::is_same_v<U, double>)
    return FieldType::Double;
  else if constexpr (std::is_enum_v<U>)
    return scalar_field_type<std::underlying_type_t<U>>();
  else {
    static_assert(std::is_integral_v<U> && sizeof(U) <= 8, "message field: unsupported member type");
    if constexpr (sizeof(U) == 1)
      return std::is_signed_v<U> ? FieldType::Int8 : FieldType::UInt8;
    else if constexpr (sizeof(U) == 2)
      return std::is_signed_v<U> ? FieldType::Int16 : FieldType::UInt16;
    else if constexpr (sizeof(U) == 4)
      return std::is_signed_v<U> ? FieldType::Int32 : FieldType::UInt32;
    else
      return std::is_signed_v<U> ? FieldType::Int64 : FieldType::UInt64;
  }
}
template <class M>
constexpr Field make_field(const char* name, size_t offset) {
  static_assert(std::rank_v<M> <= 1, "message field: only one-dimensional arrays");
  using E = std::remove_extent_t<M>;
  return Field{name, scalar_field_type<E>(), static_cast<uint16_t>(std::rank_v<M> == 1 ? std::extent_v<M> : 1),
               static_cast<uint16_t>(offset)};
}
}  // namespace detail

template <class S, size_t N>
constexpr MessageFormat make_format(const char* name, const Field (&fields)[N]) {
  static_assert(std::is_standard_layout_v<S> && std::is_trivially_copyable_v<S>, "messages are plain structs");
  return MessageFormat{name, fields, static_cast<uint16_t>(N), static_cast<uint16_t>(sizeof(S))};
}

// Whether a table plausibly lists every member: each gap between fields (and after the last) is smaller
// than the alignment that could explain it as padding. Catches a forgotten member of 4 bytes or more.
constexpr bool covers_all_members(const MessageFormat& f, uint32_t struct_align) {
  uint32_t end = 0;
  for (uint16_t i = 0; i < f.field_count; ++i) {
    const Field& fd = f.fields[i];
    if (fd.offset < end || fd.offset - end >= field_type_size(fd.type)) return false;
    end = fd.offset + fd.size();
  }
  return end <= f.struct_size && f.struct_size - end < struct_align;
}

// Sum of member sizes; equals sizeof minus padding when the table covers every member (checked per message).
constexpr uint32_t fields_size(const MessageFormat& f) {
  uint32_t s = 0;
  for (uint16_t i = 0; i < f.field_count; ++i) s += f.fields[i].size();
  return s;
}

// The format of message type T, found by argument-dependent lookup of the message_format() overload
// that NNFC_MSG_FORMAT defines beside the struct.
template <class T>
constexpr const MessageFormat& format_of() {
  return message_format(static_cast<const T*>(nullptr));
}

}  // namespace nnfc::core

// NNFC_MSG_FIELD(vehicle_attitude_s, q) -> {"q", Float, 4, offsetof(vehicle_attitude_s, q)}
#define NNFC_MSG_FIELD(Struct, member) \
  ::nnfc::core::detail::make_field<decltype(Struct::member)>(#member, offsetof(Struct, member))

// NNFC_MSG_FORMAT(vehicle_attitude_s, "vehicle_attitude", NNFC_MSG_FIELD(...), ...): in the message's
// namespace, after the struct. Defines vehicle_attitude_s_fields, vehicle_attitude_s_format and the
// message_format() overload; checks that the table starts with the timestamp and covers every member.
#define NNFC_MSG_FORMAT(Struct, topic_name, ...)                                                         \
  inline constexpr ::nnfc::core::Field Struct##_fields[] = {__VA_ARGS__};                                \
  inline constexpr ::nnfc::core::MessageFormat Struct##_format =                                         \
      ::nnfc::core::make_format<Struct>(topic_name, Struct##_fields);                                    \
  constexpr const ::nnfc::core::MessageFormat& message_format(const Struct*) { return Struct##_format; } \
  static_assert(offsetof(Struct, timestamp) == 0 && Struct##_fields[0].offset == 0,                      \
                #Struct ": timestamp must be the first member and field");                               \
  static_assert(::nnfc::core::covers_all_members(Struct##_format, alignof(Struct)),                      \
                #Struct ": the field table must list every member, in order");
