// Parameters bound to the fields of a settings struct: one line per parameter gives its name,
// the field it fills, units, range and meaning, and its default is the field's own in a
// default-made struct. From such a table come the specs the parameter checks use
// (base/parameters.h), the typed settings (read_all) and the parameter names the library's
// errors are renamed to (with_parameter_names).
//
//   using namespace binding;
//   const Bindings<Section>& b = {
//       whole<Section>("section.joint", &Section::joint, 0, 1e6, "joint of the section (0: q1)"),
//   };
//   Section s = read_all(b, params, Section{});
//
// A binding's field is the last part of its name (`joint` for section.joint) unless .as() says
// otherwise; a FieldError about that field (Section::validate's `joint`) becomes one about the
// parameter (`section.joint`).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "controllers/field_error.h"
#include "plugins/base/parameters.h"

namespace gymsim {

template <class S>
struct Binding {
  ParameterSpec spec;
  std::string field;  // the struct's name for it, as the library's errors name it
  std::function<void(const Parameters&, S&)> read;

  // the same binding with another field name
  Binding as(std::string name) && {
    field = std::move(name);
    return std::move(*this);
  }
  // the same binding taking `word` for `value` too (`auto` for 0, say); the
  // default is said as the word when it is that value
  Binding with_word(std::string word, double value) && {
    if (spec.default_value.size() == 1 && spec.default_value[0] == value) spec.default_doc = word;
    spec.words.emplace_back(std::move(word), value);
    return std::move(*this);
  }
};

template <class S>
using Bindings = std::vector<Binding<S>>;

namespace binding {
namespace detail {

constexpr double kInf = std::numeric_limits<double>::infinity();

// `field` is a member pointer or a function S& -> T&
template <class S, class F>
decltype(auto) field_of(F field, S& s) {
  return std::invoke(field, s);
}

inline std::string last_part(const std::string& name) { return name.substr(name.rfind('.') + 1); }

template <class S>
Binding<S> make(ParameterSpec spec, std::function<void(const Parameters&, S&)> read) {
  std::string field = last_part(spec.name);
  return {std::move(spec), std::move(field), std::move(read)};
}

template <class S, class F>
Binding<S> number_binding(const char* name, F field, const char* units, double lo, double hi,
                          const char* doc, bool whole, const char* default_doc) {
  S defaults{};
  ParameterSpec spec;
  spec.name = name, spec.units = units, spec.doc = doc, spec.lo = lo, spec.hi = hi;
  spec.integer = whole;
  if (whole) {  // a whole number is read as an int
    constexpr double kIntMax = std::numeric_limits<int>::max();
    spec.lo = std::max(lo, -kIntMax), spec.hi = std::min(hi, kIntMax);
  }
  if (default_doc) {
    spec.default_doc = default_doc;
  } else {
    spec.default_value = {static_cast<double>(field_of(field, defaults))};
  }
  return make<S>(spec, [field, name = spec.name](const Parameters& p, S& s) {
    using T = std::decay_t<decltype(field_of(field, s))>;
    if constexpr (std::is_same_v<T, bool>) {
      field_of(field, s) = p.integer(name) != 0;
    } else if constexpr (std::is_integral_v<T>) {
      field_of(field, s) = p.integer(name);
    } else {
      field_of(field, s) = p.number(name);
    }
  });
}

}  // namespace detail

// a real number in [lo, hi]
template <class S, class F>
Binding<S> number(const char* name, F field, const char* units, double lo, double hi,
                  const char* doc) {
  return detail::number_binding<S>(name, field, units, lo, hi, doc, false, nullptr);
}

// a real number in (lo, hi]: lo itself is no value (a radius that must be positive)
template <class S, class F>
Binding<S> number_above(const char* name, F field, const char* units, double lo, double hi,
                        const char* doc) {
  Binding<S> b = detail::number_binding<S>(name, field, units, lo, hi, doc, false, nullptr);
  b.spec.lo_open = true;
  return b;
}

// a whole number in [lo, hi] (an int, a bool as 0/1, or a sign)
template <class S, class F>
Binding<S> whole(const char* name, F field, double lo, double hi, const char* doc) {
  return detail::number_binding<S>(name, field, "", lo, hi, doc, true, nullptr);
}

// a number whose default depends on the model or the start: `default_doc` says which
template <class S, class F>
Binding<S> derived(const char* name, F field, const char* units, double lo, double hi,
                   const char* default_doc, const char* doc) {
  return detail::number_binding<S>(name, field, units, lo, hi, doc, false, default_doc);
}

// a text naming one value of an enum (to_string gives the names)
template <class S, class F, class E>
Binding<S> choice(const char* name, F field, std::vector<E> values, const char* doc) {
  S defaults{};
  ParameterSpec spec;
  spec.name = name, spec.kind = ParameterSpec::Kind::text, spec.doc = doc;
  spec.default_text = to_string(detail::field_of(field, defaults));
  for (E v : values) spec.choices.push_back(to_string(v));
  return detail::make<S>(spec, [field, values, name = spec.name](const Parameters& p, S& s) {
    for (E v : values) {
      if (p.text(name) == to_string(v)) detail::field_of(field, s) = v;
    }
  });
}

// a free text (a file name) in a std::string field
template <class S, class F>
Binding<S> text(const char* name, F field, const char* default_doc, const char* doc) {
  S defaults{};
  ParameterSpec spec;
  spec.name = name, spec.kind = ParameterSpec::Kind::text, spec.doc = doc;
  spec.default_text = detail::field_of(field, defaults);
  spec.default_doc = default_doc;
  return detail::make<S>(spec, [field, name = spec.name](const Parameters& p, S& s) {
    detail::field_of(field, s) = p.text(name);
  });
}

// A vector in an Eigen vector field, or a std::optional of one; with `default_doc` the table has
// no number for its default, the words say what happens without it. `sized`: its length is fixed
// (`length`), any, or the model's.
template <class S, class F>
Binding<S> vector(const char* name, F field, const char* units, ParameterSpec::Length sized,
                  int length, const char* default_doc, const char* doc) {
  S defaults{};
  ParameterSpec spec;
  spec.name = name, spec.kind = ParameterSpec::Kind::vector, spec.units = units, spec.doc = doc;
  spec.sized = sized, spec.length = length;
  if (default_doc) spec.default_doc = default_doc;
  using T = std::decay_t<decltype(detail::field_of(field, defaults))>;
  // a default said in words (the model's, the robot's) has no number in the table
  if constexpr (!std::is_same_v<T, std::optional<Eigen::VectorXd>>) {
    if (!default_doc) {
      const auto& d = detail::field_of(field, defaults);
      spec.default_value.assign(d.data(), d.data() + d.size());
    }
  }
  return detail::make<S>(spec, [field, name = spec.name](const Parameters& p, S& s) {
    const std::vector<double>& v = p.vector(name);
    detail::field_of(field, s) =
        Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
  });
}

// a vector of any length with its own reader (values not stored as they are)
template <class S>
Binding<S> vector_read(const char* name, const char* units, const char* default_doc,
                       const char* doc, std::function<void(const std::vector<double>&, S&)> read) {
  ParameterSpec spec;
  spec.name = name, spec.kind = ParameterSpec::Kind::vector, spec.units = units, spec.doc = doc;
  spec.sized = ParameterSpec::Length::any, spec.default_doc = default_doc;
  return detail::make<S>(
      spec, [read, name = spec.name](const Parameters& p, S& s) { read(p.vector(name), s); });
}

}  // namespace binding

// `s` with every parameter of `bindings` that is set in `p`
template <class S>
S read_all(const Bindings<S>& bindings, const Parameters& p, S s) {
  for (const Binding<S>& b : bindings) {
    if (p.is_set(b.spec.name)) b.read(p, s);
  }
  return s;
}

// the specs of `bindings`, in order
template <class S>
std::vector<ParameterSpec> specs_of(const Bindings<S>& bindings) {
  std::vector<ParameterSpec> specs;
  for (const Binding<S>& b : bindings) specs.push_back(b.spec);
  return specs;
}

// Runs body(); a FieldError about a field of `bindings` comes out about its parameter, and the
// other fields of `bindings` its message names (in backquotes) are named as parameters too.
template <class S, class Body>
auto with_parameter_names(const Bindings<S>& bindings, Body body) {
  try {
    return body();
  } catch (const FieldError& e) {
    std::string field = e.field(), message = e.message();
    bool renamed = false;
    for (const Binding<S>& b : bindings) {
      if (!renamed && b.field == e.field()) field = b.spec.name, renamed = true;
      const std::string quoted = "`" + b.field + "`";
      for (size_t at = message.find(quoted); at != std::string::npos;
           at = message.find(quoted, at + b.spec.name.size() + 2))
        message.replace(at, quoted.size(), "`" + b.spec.name + "`");
    }
    if (field == e.field() && message == e.message()) throw;
    throw FieldError(field, message);
  }
}

}  // namespace gymsim
