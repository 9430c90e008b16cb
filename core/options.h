// Reflection for options structs, so that one declaration of a field serves
// the command line (`--tracker.background.threshold_margin`), the JSON stored
// with each run (provenance) and a config file.
//
// An options struct declares
//   template <typename V> void VisitFields(V& v) {
//     v.Field("min_blob_area_px", min_blob_area_px, "smallest blob kept, px (§3.1)");
//     v.Field("quantile", quantile, "quantile of ...", Range(0, 1));  // valid values
//     v.Group("background", background);   // a nested options struct
//   }
// and a visitor provides `Field(name, T&, doc)`, `Field(name, T&, doc, Range)`
// and `Group(name, S&)`. A field may be an enum with a name table
// (core/enum_names.h): visitors read and write it by name. The ranges are checked by ValidateRanges(), so a
// struct's Validate() only adds what a range cannot say (names, relations).
#pragma once

#include <sstream>
#include <string>
#include <type_traits>

#include "core/enum_names.h"
#include "core/status.h"

namespace vidx {

// For Validate(): ok if lo <= value <= hi, else InvalidArgument
// "<name> must be in [lo, hi], got <value>".
template <typename T>
Status CheckRange(const std::string& name, T value, T lo, T hi) {
  if (value >= lo && value <= hi) return Status::Ok();
  std::ostringstream message;
  message << name << " must be in [" << lo << ", " << hi << "], got " << value;
  return Status::InvalidArgument(message.str());
}

// For Validate(): ok if 0 < value <= 1, else InvalidArgument
// "<name> must be in (0, 1], got <value>" (a range that excludes its lower
// bound, which Range cannot say).
inline Status CheckPositiveFraction(const std::string& name, double value) {
  if (value > 0 && value <= 1) return Status::Ok();
  std::ostringstream message;
  message << name << " must be in (0, 1], got " << value;
  return Status::InvalidArgument(message.str());
}

// The closed interval of a field's valid values, in the field's units. The
// bounds are evaluated when the fields are visited, so one may be another
// field (e.g. Range(min_threshold, 255)).
struct Range {
  double lo;
  double hi;
  Range(double lo_value, double hi_value) : lo(lo_value), hi(hi_value) {}
};

// Visits every field and reports its full dotted name, e.g. to list them.
// `fn` is called as fn(name, value, doc), or, when it takes a fourth
// argument, fn(name, value, doc, const Range*) (null: no range).
template <typename Fn>
class DottedNameVisitor {
 public:
  explicit DottedNameVisitor(Fn fn, std::string prefix = "") : fn_(fn), prefix_(std::move(prefix)) {}
  template <typename T>
  void Field(const char* name, T& value, const char* doc) {
    Call(name, value, doc, nullptr);
  }
  template <typename T>
  void Field(const char* name, T& value, const char* doc, const Range& range) {
    Call(name, value, doc, &range);
  }
  template <typename S>
  void Group(const char* name, S& sub) {
    DottedNameVisitor<Fn> inner(fn_, prefix_ + name + ".");
    sub.VisitFields(inner);
  }

 private:
  template <typename T>
  void Call(const char* name, T& value, const char* doc, const Range* range) {
    if constexpr (std::is_invocable_v<Fn&, const std::string&, T&, const char*, const Range*>) {
      fn_(prefix_ + name, value, doc, range);
    } else {
      fn_(prefix_ + name, value, doc);
    }
  }

  Fn fn_;
  std::string prefix_;
};

// Calls fn(dotted_name, field_ref, doc) for every field of `options`.
template <typename S, typename Fn>
void ForEachOption(S& options, Fn fn, const std::string& prefix = "") {
  DottedNameVisitor<Fn> visitor(fn, prefix);
  options.VisitFields(visitor);
}

namespace internal {

// Checks every ranged field of one struct (not its groups: each struct's
// Validate() checks its own) and keeps the first failure.
class RangeVisitor {
 public:
  RangeVisitor(std::string prefix, Status* status) : prefix_(std::move(prefix)), status_(status) {}
  template <typename T>
  void Field(const char*, T&, const char*) {}
  template <typename T>
  void Field(const char* name, T& value, const char*, const Range& range) {
    static_assert(std::is_arithmetic_v<T>, "a Range needs a number");
    if (!status_->ok()) return;
    *status_ = CheckRange<T>(prefix_ + name, value, static_cast<T>(range.lo), static_cast<T>(range.hi));
  }
  template <typename S>
  void Group(const char*, S&) {}

 private:
  std::string prefix_;
  Status* status_;
};

}  // namespace internal

// InvalidArgument "<prefix><name> must be in [lo, hi], got <value>" for the
// first field of `options` (not of its groups) outside its Range; NaN is
// outside every range.
template <typename S>
Status ValidateRanges(const S& options, const std::string& prefix = "") {
  Status status;
  internal::RangeVisitor v(prefix, &status);
  const_cast<S&>(options).VisitFields(v);  // Visiting does not modify.
  return status;
}

}  // namespace vidx
