#pragma once
/// @file
/// One configuration key (or one validated field): its name, type, allowed
/// range and meaning, bound type-safely to a member of a stage's configuration
/// struct. Each stage keeps its table beside its configuration struct
/// (e.g. dsp/detector_keys.hpp) and checks every field's own range with
/// `first_out_of_range`; the stage's validation then holds only the rules that
/// join several fields. The firmware's key = value parser (firmware/config)
/// composes the stage tables, so a key's range is written once.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <type_traits>

namespace radavoid::keys {

enum class KeyType : std::uint8_t {
  kU8,
  kU16,
  kU32,
  kU64,
  kF32,
  kBool,
  kEnum,          ///< one of `names`, stored as its index in a u8-sized enum
  kChannelOrder,  ///< four letters, a permutation of A E T R (std::array<char, 4>)
};

/// A key's name, type, allowed range and meaning (where the value lives is
/// the binding, Key<C>).
struct KeyInfo {
  std::string_view name{};  ///< made from a string literal, so name.data() is NUL-terminated
  std::int64_t min_int{};   ///< integer types: allowed range, inclusive
  std::int64_t max_int{};
  std::span<const std::string_view> names{};  ///< kEnum: the allowed values, in enum order
  std::string_view meaning{};                 ///< unit and description (for `help` and docs/configuration.md)
  float min_f32{};                            ///< kF32: allowed range
  float max_f32{};
  KeyType type{};
  bool power_of_two{};   ///< integer must also be a power of two
  bool min_exclusive{};  ///< kF32: the lower bound itself is not allowed
  bool max_exclusive{};  ///< kF32: the upper bound itself is not allowed
};

/// A value of any key type, as read from or written to a field.
struct KeyValue {
  std::uint64_t integer = 0;      ///< kU8..kU64, kBool (0/1), kEnum (the index)
  float real = 0.0F;              ///< kF32
  std::array<char, 4> letters{};  ///< kChannelOrder
};

/// A u8-sized enum field, read and written as its index.
template <class C>
struct EnumAccess {
  std::uint8_t (*get)(const C&) noexcept;
  void (*set)(C&, std::uint8_t) noexcept;
};

/// Where a key's value lives in C: a pointer to member of exactly the key's
/// type (the active member is the one KeyInfo::type names).
template <class C>
union KeyMember {
  std::uint8_t C::*u8;
  std::uint16_t C::*u16;
  std::uint32_t C::*u32;
  std::uint64_t C::*u64;
  float C::*f32;
  bool C::*boolean;
  std::array<char, 4> C::*letters;
  EnumAccess<C> enumeration;
  constexpr KeyMember(std::uint8_t C::*m) noexcept : u8(m) {}
  constexpr KeyMember(std::uint16_t C::*m) noexcept : u16(m) {}
  constexpr KeyMember(std::uint32_t C::*m) noexcept : u32(m) {}
  constexpr KeyMember(std::uint64_t C::*m) noexcept : u64(m) {}
  constexpr KeyMember(float C::*m) noexcept : f32(m) {}
  constexpr KeyMember(bool C::*m) noexcept : boolean(m) {}
  constexpr KeyMember(std::array<char, 4> C::*m) noexcept : letters(m) {}
  constexpr KeyMember(EnumAccess<C> e) noexcept : enumeration(e) {}
};

/// One key of configuration struct C.
template <class C>
struct Key {
  using Config = C;
  KeyInfo info;
  KeyMember<C> member;
};

namespace detail {
template <class T>
constexpr KeyType integer_type() noexcept {
  static_assert(std::is_same_v<T, std::uint8_t> || std::is_same_v<T, std::uint16_t> ||
                    std::is_same_v<T, std::uint32_t> || std::is_same_v<T, std::uint64_t>,
                "integer keys are u8, u16, u32 or u64 fields");
  if constexpr (std::is_same_v<T, std::uint8_t>) return KeyType::kU8;
  if constexpr (std::is_same_v<T, std::uint16_t>) return KeyType::kU16;
  if constexpr (std::is_same_v<T, std::uint32_t>) return KeyType::kU32;
  return KeyType::kU64;
}
template <class M>
struct MemberOf;
template <class C, class T>
struct MemberOf<T C::*> {
  using Class = C;
  using Type = T;
};
template <auto M>
std::uint8_t get_enum(const typename MemberOf<decltype(M)>::Class& c) noexcept {
  return static_cast<std::uint8_t>(c.*M);
}
template <auto M>
void set_enum(typename MemberOf<decltype(M)>::Class& c, std::uint8_t v) noexcept {
  c.*M = static_cast<typename MemberOf<decltype(M)>::Type>(v);
}
}  // namespace detail

// --- Table helpers: one line per key -------------------------------------------------------------

/// An integer in lo..hi (and a power of two when `power_of_two`).
template <class C, class T>
constexpr Key<C> integer_key(const char* name, T C::*m, std::int64_t lo, std::int64_t hi, std::string_view meaning,
                             bool power_of_two = false) noexcept {
  return {{.name = name,
           .min_int = lo,
           .max_int = hi,
           .meaning = meaning,
           .type = detail::integer_type<T>(),
           .power_of_two = power_of_two},
          m};
}
/// A float in [lo, hi]; `open_lo` / `open_hi` exclude the bound itself: "(0, 2]".
template <class C>
constexpr Key<C> float_key(const char* name, float C::*m, float lo, bool open_lo, float hi, bool open_hi,
                           std::string_view meaning) noexcept {
  return {{.name = name,
           .meaning = meaning,
           .min_f32 = lo,
           .max_f32 = hi,
           .type = KeyType::kF32,
           .min_exclusive = open_lo,
           .max_exclusive = open_hi},
          m};
}
template <class C>
constexpr Key<C> bool_key(const char* name, bool C::*m, std::string_view meaning) noexcept {
  return {{.name = name, .max_int = 1, .meaning = meaning, .type = KeyType::kBool}, m};
}
/// One of `names` (in the order of the enum's values 0, 1, ...).
template <auto M>
constexpr auto enum_key(const char* name, std::span<const std::string_view> names, std::string_view meaning) noexcept {
  using C = typename detail::MemberOf<decltype(M)>::Class;
  using E = typename detail::MemberOf<decltype(M)>::Type;
  static_assert(std::is_enum_v<E> && sizeof(E) == 1, "enum keys are u8-sized enum fields");
  return Key<C>{{.name = name,
                 .max_int = static_cast<std::int64_t>(names.size()) - 1,
                 .names = names,
                 .meaning = meaning,
                 .type = KeyType::kEnum},
                EnumAccess<C>{&detail::get_enum<M>, &detail::set_enum<M>}};
}
/// Four letters, a permutation of A E T R.
template <class C>
constexpr Key<C> channel_order_key(const char* name, std::array<char, 4> C::*m, std::string_view meaning) noexcept {
  return {{.name = name, .meaning = meaning, .type = KeyType::kChannelOrder}, m};
}

// --- Reading, writing and checking a field -------------------------------------------------------

// Out of line (one copy per configuration struct, not one per use): flash.
template <class C>
[[nodiscard, gnu::noinline]] KeyValue get(const Key<C>& k, const C& c) noexcept {
  KeyValue v;
  switch (k.info.type) {
    case KeyType::kU8:
      v.integer = c.*k.member.u8;
      break;
    case KeyType::kU16:
      v.integer = c.*k.member.u16;
      break;
    case KeyType::kU32:
      v.integer = c.*k.member.u32;
      break;
    case KeyType::kU64:
      v.integer = c.*k.member.u64;
      break;
    case KeyType::kF32:
      v.real = c.*k.member.f32;
      break;
    case KeyType::kBool:
      v.integer = (c.*k.member.boolean) ? 1U : 0U;
      break;
    case KeyType::kEnum:
      v.integer = k.member.enumeration.get(c);
      break;
    case KeyType::kChannelOrder:
      v.letters = c.*k.member.letters;
      break;
  }
  return v;
}

/// Stores `v` (in range: in_range(k.info, v)) into the field.
template <class C>
[[gnu::noinline]] void set(const Key<C>& k, C& c, const KeyValue& v) noexcept {
  switch (k.info.type) {
    case KeyType::kU8:
      c.*k.member.u8 = static_cast<std::uint8_t>(v.integer);
      break;
    case KeyType::kU16:
      c.*k.member.u16 = static_cast<std::uint16_t>(v.integer);
      break;
    case KeyType::kU32:
      c.*k.member.u32 = static_cast<std::uint32_t>(v.integer);
      break;
    case KeyType::kU64:
      c.*k.member.u64 = v.integer;
      break;
    case KeyType::kF32:
      c.*k.member.f32 = v.real;
      break;
    case KeyType::kBool:
      c.*k.member.boolean = v.integer != 0U;
      break;
    case KeyType::kEnum:
      k.member.enumeration.set(c, static_cast<std::uint8_t>(v.integer));
      break;
    case KeyType::kChannelOrder:
      c.*k.member.letters = v.letters;
      break;
  }
}

/// Whether `v` is inside the key's allowed range (false for NaN).
[[nodiscard, gnu::noinline]] inline bool in_range(const KeyInfo& k, const KeyValue& v) noexcept {
  switch (k.type) {
    case KeyType::kF32: {
      const bool above_min = k.min_exclusive ? v.real > k.min_f32 : v.real >= k.min_f32;
      const bool below_max = k.max_exclusive ? v.real < k.max_f32 : v.real <= k.max_f32;
      return above_min && below_max;
    }
    case KeyType::kChannelOrder: {
      // A permutation of A E T R: each letter once.
      bool ok = true;
      for (const char letter : {'A', 'E', 'T', 'R'}) {
        int count = 0;
        for (const char c : v.letters) count += c == letter ? 1 : 0;
        ok = ok && count == 1;
      }
      return ok;
    }
    case KeyType::kU8:
    case KeyType::kU16:
    case KeyType::kU32:
    case KeyType::kU64:
    case KeyType::kBool:
    case KeyType::kEnum:
      break;
  }
  // Every integer range lies inside [0, INT64_MAX].
  if (v.integer > static_cast<std::uint64_t>(k.max_int) || static_cast<std::int64_t>(v.integer) < k.min_int) {
    return false;
  }
  return !k.power_of_two || (v.integer != 0U && (v.integer & (v.integer - 1U)) == 0U);
}

/// The first field of `c` outside its own range, or nullptr.
template <class C>
[[nodiscard, gnu::noinline]] const KeyInfo* first_out_of_range(std::span<const Key<C>> table, const C& c) noexcept {
  for (const Key<C>& k : table) {
    if (!in_range(k.info, get(k, c))) return &k.info;
  }
  return nullptr;
}
template <class C, std::size_t N>
[[nodiscard]] const KeyInfo* first_out_of_range(const Key<C> (&table)[N], const C& c) noexcept {
  return first_out_of_range(std::span<const Key<C>>(table), c);
}

}  // namespace radavoid::keys
