// Options structs (core/options.h reflection) to and from JSON: the JSON
// stored with every run, config files, and the options written with rendered data.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "core/options.h"
#include "core/status.h"

namespace vidx {

// One field's value as JSON: an enum by its name.
template <typename T>
nlohmann::json OptionValueJson(const T& value) {
  if constexpr (kHasEnumNames<T>) {
    return NameOf(value);
  } else {
    return value;
  }
}

namespace internal {

class ToJsonVisitor {
 public:
  explicit ToJsonVisitor(nlohmann::json* out) : out_(out) {}
  template <typename T>
  void Field(const char* name, T& value, const char* /*doc*/) {
    (*out_)[name] = OptionValueJson(value);
  }
  template <typename T>
  void Field(const char* name, T& value, const char* doc, const Range&) {
    Field(name, value, doc);
  }
  template <typename S>
  void Group(const char* name, S& sub) {
    nlohmann::json inner = nlohmann::json::object();
    ToJsonVisitor v(&inner);
    sub.VisitFields(v);
    (*out_)[name] = inner;
  }

 private:
  nlohmann::json* out_;
};

class FromJsonVisitor {
 public:
  FromJsonVisitor(const nlohmann::json& in, std::string prefix, Status* status)
      : in_(in), prefix_(std::move(prefix)), status_(status) {}
  template <typename T>
  void Field(const char* name, T& value, const char* /*doc*/) {
    if (!status_->ok() || !in_.contains(name)) return;
    try {
      if constexpr (kHasEnumNames<T>) {
        StatusOr<T> parsed = ParseEnum<T>(in_.at(name).get<std::string>(), "option " + prefix_ + name);
        if (parsed.ok()) {
          value = *parsed;
        } else {
          *status_ = parsed.status();
        }
      } else {
        value = in_.at(name).get<T>();
      }
    } catch (const nlohmann::json::exception&) {
      *status_ = Status::InvalidArgument("option " + prefix_ + name + " has the wrong type: " + in_.at(name).dump());
    }
  }
  template <typename T>
  void Field(const char* name, T& value, const char* doc, const Range&) {
    Field(name, value, doc);
  }
  template <typename S>
  void Group(const char* name, S& sub) {
    if (!status_->ok() || !in_.contains(name)) return;
    FromJsonVisitor v(in_.at(name), prefix_ + name + ".", status_);
    sub.VisitFields(v);
  }

 private:
  const nlohmann::json& in_;
  std::string prefix_;
  Status* status_;
};

}  // namespace internal

template <typename S>
nlohmann::json OptionsToJson(const S& options) {
  nlohmann::json out = nlohmann::json::object();
  internal::ToJsonVisitor v(&out);
  const_cast<S&>(options).VisitFields(v);  // Visiting does not modify.
  return out;
}

// Sets the fields present in `json`; others keep their values. Unknown keys
// are ignored so that newer files still load.
template <typename S>
Status OptionsFromJson(const nlohmann::json& json, S* options) {
  Status status;
  internal::FromJsonVisitor v(json, "", &status);
  options->VisitFields(v);
  return status;
}

}  // namespace vidx
