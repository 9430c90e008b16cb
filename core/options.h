// Reflection for options structs, so that one declaration of a field serves
// the command line (`--tracker.background.threshold_margin`), the JSON stored
// with each run (provenance) and a config file.
//
// An options struct declares
//   template <typename V> void VisitFields(V& v) {
//     v.Field("min_blob_area_px", min_blob_area_px, "smallest blob kept, px (§3.1)");
//     v.Group("background", background);   // a nested options struct
//   }
// and a visitor provides `Field(name, T&, doc)` and `Group(name, S&)`.
#pragma once

#include <sstream>
#include <string>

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

// Visits every field and reports its full dotted name, e.g. to list them.
template <typename Fn>
class DottedNameVisitor {
 public:
  explicit DottedNameVisitor(Fn fn, std::string prefix = "") : fn_(fn), prefix_(std::move(prefix)) {}
  template <typename T>
  void Field(const char* name, T& value, const char* doc) {
    fn_(prefix_ + name, value, doc);
  }
  template <typename S>
  void Group(const char* name, S& sub) {
    DottedNameVisitor<Fn> inner(fn_, prefix_ + name + ".");
    sub.VisitFields(inner);
  }

 private:
  Fn fn_;
  std::string prefix_;
};

// Calls fn(dotted_name, field_ref, doc) for every field of `options`.
template <typename S, typename Fn>
void ForEachOption(S& options, Fn fn, const std::string& prefix = "") {
  DottedNameVisitor<Fn> visitor(fn, prefix);
  options.VisitFields(visitor);
}

}  // namespace vidx
