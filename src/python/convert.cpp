#include "python/convert.hpp"

#include <cmath>
#include <cstdint>
#include <utility>

#include <fmt/format.h>

namespace bipedsim::python {

py::object to_python(const Json& value) {
  switch (value.type()) {
    case Json::value_t::null:
      return py::none();
    case Json::value_t::boolean:
      return py::bool_(value.get<bool>());
    case Json::value_t::number_integer:
      return py::int_(value.get<std::int64_t>());
    case Json::value_t::number_unsigned:
      return py::int_(value.get<std::uint64_t>());
    case Json::value_t::number_float: {
      const double v = value.get<double>();
      return std::isfinite(v) ? py::object(py::float_(v)) : py::object(py::none());
    }
    case Json::value_t::string:
      return py::str(value.get_ref<const std::string&>());
    case Json::value_t::array: {
      py::list list;
      for (const Json& item : value) list.append(to_python(item));
      return list;
    }
    case Json::value_t::object: {
      py::dict dict;
      for (auto it = value.begin(); it != value.end(); ++it)
        dict[py::str(it.key())] = to_python(it.value());
      return dict;
    }
    case Json::value_t::binary:
    case Json::value_t::discarded:
      break;
  }
  throw std::logic_error("a JSON value of a kind the library never writes (binary or discarded)");
}

py::dict columns_to_dict(const std::vector<std::string>& names,
                         const std::vector<std::vector<double>>& values) {
  py::dict dict;
  for (std::size_t c = 0; c < names.size(); ++c) {
    const std::vector<double> none;
    const std::vector<double>& column = c < values.size() ? values[c] : none;
    dict[py::str(names[c])] =
        py::array_t<double>(static_cast<py::ssize_t>(column.size()), column.data());
  }
  return dict;
}

VecX to_vector(const py::handle& array, const char* what, Eigen::Index size,
               const std::string& meaning) {
  using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;
  Array a;
  try {
    a = Array::ensure(array);
  } catch (const py::error_already_set&) {
    a = Array();
  }
  if (!a)
    throw py::type_error(fmt::format("{} is a {}; expected a 1-D array of {} numbers ({})", what,
                                     std::string(py::str(py::type::of(array).attr("__name__"))),
                                     size, meaning));
  if (a.ndim() != 1 || a.shape(0) != size) {
    std::string shape;
    for (py::ssize_t d = 0; d < a.ndim(); ++d)
      shape += fmt::format("{}{}", d ? ", " : "", a.shape(d));
    if (a.ndim() == 1) shape += ",";
    throw py::value_error(
        fmt::format("{} has shape ({}); expected ({},): {}", what, shape, size, meaning));
  }
  return Eigen::Map<const VecX>(a.data(), size);
}

py::array_t<double> to_array(const VecX& v) {
  return py::array_t<double>(static_cast<py::ssize_t>(v.size()), v.data());
}

py::array_t<double> to_array(const MatX& m) {
  // Eigen stores columns; NumPy's default order is rows: copy element by element.
  py::array_t<double> a({static_cast<py::ssize_t>(m.rows()), static_cast<py::ssize_t>(m.cols())});
  auto out = a.mutable_unchecked<2>();
  for (Eigen::Index r = 0; r < m.rows(); ++r)
    for (Eigen::Index c = 0; c < m.cols(); ++c) out(r, c) = m(r, c);
  return a;
}

std::string path_text(const py::handle& path) {
  return py::str(py::module_::import("os").attr("fspath")(path));
}

std::string override_value_text(const py::handle& value) {
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>() ? "true" : "false";
  // NumPy scalars too: an integer has __index__, a float converts by __float__.
  if (py::hasattr(value, "__index__") && !py::isinstance<py::float_>(value))
    return py::str(py::int_(py::reinterpret_borrow<py::object>(value)));
  if (py::isinstance<py::float_>(value) || py::hasattr(value, "__float__"))
    return py::repr(py::float_(py::reinterpret_borrow<py::object>(value)));  // shortest round trip
  try {
    return py::module_::import("json").attr("dumps")(value).cast<std::string>();
  } catch (const py::error_already_set&) {
    throw py::type_error(fmt::format(
        "an override's value is a {}; expected a str, a number, a bool, or a list or dict of those",
        std::string(py::str(py::type::of(value).attr("__name__")))));
  }
}

std::vector<Override> overrides_from(const py::handle& set) {
  std::vector<Override> overrides;
  if (set.is_none()) return overrides;
  if (py::isinstance<py::dict>(set)) {
    for (auto [key, value] : py::reinterpret_borrow<py::dict>(set)) {
      if (!py::isinstance<py::str>(key))
        throw py::type_error("set= keys are dotted scenario paths (str), e.g. 'duration_s'");
      overrides.push_back(
          parse_override(key.cast<std::string>() + "=" + override_value_text(value)));
    }
    return overrides;
  }
  if (py::isinstance<py::str>(set))
    throw py::type_error(
        "set= is a dict {key: value} or a list of 'key=value' strings, not one str");
  for (const py::handle item : set) {
    if (!py::isinstance<py::str>(item))
      throw py::type_error("set= as a list holds 'key=value' strings");
    overrides.push_back(parse_override(item.cast<std::string>()));
  }
  return overrides;
}

// ---------------------------------------------------------------------------------------------

Keywords::Keywords(const py::kwargs& kwargs, std::string function)
    // A copy: consuming names must not change the caller's dict.
    : remaining_(py::reinterpret_steal<py::dict>(PyDict_Copy(kwargs.ptr()))),
      function_(std::move(function)) {}

bool Keywords::has(const char* name) const { return remaining_.contains(name); }

std::optional<py::object> Keywords::take(const char* name) {
  accepted_.emplace_back(name);
  if (!remaining_.contains(name)) return std::nullopt;
  py::object value = remaining_[name];
  PyDict_DelItemString(remaining_.ptr(), name);
  return value;
}

void Keywords::type_error(const char* name, const py::handle& value, const char* expected) {
  throw py::type_error(fmt::format("{}: {} is {}; expected {}", function_, name,
                                   std::string(py::repr(value)), expected));
}

void Keywords::number(const char* name, double& field) {
  const auto value = take(name);
  if (!value) return;
  if (py::isinstance<py::bool_>(*value) || !py::hasattr(*value, "__float__"))
    type_error(name, *value, "a number");
  field = py::float_(*value).cast<double>();
}

void Keywords::number(const char* name, std::optional<double>& field) {
  const auto value = take(name);
  if (!value) return;
  if (value->is_none()) {
    field.reset();
    return;
  }
  if (py::isinstance<py::bool_>(*value) || !py::hasattr(*value, "__float__"))
    type_error(name, *value, "a number or None");
  field = py::float_(*value).cast<double>();
}

void Keywords::integer(const char* name, int& field) {
  const auto value = take(name);
  if (!value) return;
  if (py::isinstance<py::bool_>(*value) || !py::hasattr(*value, "__index__"))
    type_error(name, *value, "an integer");
  try {
    field = py::int_(*value).cast<int>();
  } catch (const py::cast_error&) {
    type_error(name, *value, "an integer that fits in an int");
  }
}

void Keywords::flag(const char* name, bool& field) {
  const auto value = take(name);
  if (!value) return;
  if (!py::isinstance<py::bool_>(*value)) type_error(name, *value, "True or False");
  field = value->cast<bool>();
}

void Keywords::text(const char* name, std::string& field) {
  const auto value = take(name);
  if (!value) return;
  if (!py::isinstance<py::str>(*value)) type_error(name, *value, "a str");
  field = value->cast<std::string>();
}

void Keywords::pair_text(const char* name, std::string& field) {
  const auto value = take(name);
  if (!value) return;
  if (py::isinstance<py::str>(*value)) {
    field = value->cast<std::string>();
    return;
  }
  if (!py::isinstance<py::sequence>(*value) || py::len(*value) != 2)
    type_error(name, *value, "two numbers (low, high) or a str 'low,high'");
  const py::sequence pair = py::reinterpret_borrow<py::sequence>(*value);
  field = override_value_text(pair[0]) + "," + override_value_text(pair[1]);
}

void Keywords::finish() {
  if (remaining_.empty()) return;
  std::string unknown, accepted;
  for (auto [key, value] : remaining_)
    unknown += (unknown.empty() ? "" : ", ") + std::string(py::str(key));
  for (const auto& n : accepted_) accepted += (accepted.empty() ? "" : ", ") + n;
  throw py::type_error(
      fmt::format("{}: unknown keyword {}; accepted: {}", function_, unknown, accepted));
}

}  // namespace bipedsim::python
