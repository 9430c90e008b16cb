// Name tables for enums that are options, so that an option is an enum in
// the code and a word on the command line, in config files, in the JSON
// stored with every run and in model files.
//
//   enum class BackgroundMethod { kThesis, kMog2, kKnn };
//   template <>
//   struct EnumNames<BackgroundMethod> {
//     static constexpr EnumName<BackgroundMethod> kTable[] = {
//         {BackgroundMethod::kThesis, "thesis"}, {BackgroundMethod::kMog2, "mog2"}, {BackgroundMethod::kKnn, "knn"}};
//   };
//
// The options visitors (core/options.h, core/options_json.h, cli/cli.h)
// read and write such a field by its names.
#pragma once

#include <string>
#include <string_view>
#include <type_traits>

#include "core/limits.h"
#include "core/status.h"

namespace vidx {

template <typename E>
struct EnumName {
  E value;
  const char* name;
};

// Specialised for each named enum with a `static constexpr EnumName<E> kTable[]`.
template <typename E>
struct EnumNames;

template <typename E, typename = void>
struct HasEnumNames : std::false_type {};
template <typename E>
struct HasEnumNames<E, std::void_t<decltype(EnumNames<E>::kTable)>> : std::true_type {};
template <typename E>
inline constexpr bool kHasEnumNames = HasEnumNames<E>::value;

// The name `table` gives `value`, or `fallback` for a value it does not list.
// Also for enums that are not options (no EnumNames), with a local table.
template <typename E, size_t N>
const char* NameIn(const EnumName<E> (&table)[N], E value, const char* fallback) {
  for (const EnumName<E>& entry : table) {
    if (entry.value == value) return entry.name;
  }
  return fallback;
}

// The name of `value` ("?" for a value outside the table).
template <typename E>
const char* NameOf(E value) {
  return NameIn(EnumNames<E>::kTable, value, "?");
}

// The names in table order, as a message lists them: "a, b or c".
template <typename E>
std::string EnumNameList() {
  std::string list;
  const size_t n = std::size(EnumNames<E>::kTable);
  for (size_t i = 0; i < n; ++i) {
    if (i > 0) list += i + 1 == n ? " or " : ", ";
    list += EnumNames<E>::kTable[i].name;
  }
  return list;
}

// Sets *value to the enum called `name` and returns true; false (and
// *value unchanged) when no entry has that name.
template <typename E>
bool EnumFromName(std::string_view name, E* value) {
  for (const EnumName<E>& entry : EnumNames<E>::kTable) {
    if (name == entry.name) {
      *value = entry.value;
      return true;
    }
  }
  return false;
}

// The enum called `name`, or InvalidArgument "<what> must be a, b or c, got 'x'".
template <typename E>
StatusOr<E> ParseEnum(std::string_view name, const std::string& what) {
  E value{};
  if (EnumFromName(name, &value)) return value;
  return Status::InvalidArgument(what + " must be " + EnumNameList<E>() + ", got '" + Printable(std::string(name)) +
                                 "'");
}

}  // namespace vidx
