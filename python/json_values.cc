#include "python/json_values.h"

#include <cmath>
#include <cstdint>
#include <string>
#include <utility>

namespace ltldmp::python {

namespace py = pybind11;

py::object ToPython(const experiments::JsonValue& value) {
  struct Convert {
    py::object operator()(std::nullptr_t) const { return py::none(); }
    py::object operator()(bool v) const { return py::bool_(v); }
    py::object operator()(std::int64_t v) const { return py::int_(v); }
    py::object operator()(std::uint64_t v) const { return py::int_(v); }
    py::object operator()(double v) const {
      return std::isfinite(v) ? py::object(py::float_(v)) : py::object(py::none());
    }
    py::object operator()(const std::string& v) const { return py::str(v); }
    py::object operator()(const experiments::JsonArray& array) const {
      py::list list;
      for (const experiments::JsonValue& item : array) list.append(ToPython(item));
      return std::move(list);
    }
    py::object operator()(const experiments::JsonObject& object) const {
      py::dict dict;
      for (const auto& [key, item] : object) dict[py::str(key)] = ToPython(item);
      return std::move(dict);
    }
  };
  return std::visit(Convert{}, value.variant());
}

}  // namespace ltldmp::python
