#include "python/arrays.h"

#include <cmath>
#include <sstream>

namespace ltldmp::python {

py::array_t<double> AsFloat64(const py::handle& object, const std::string& name) {
  if (py::isinstance<py::array>(object)) {
    const py::array array = py::reinterpret_borrow<py::array>(object);
    if (!array.dtype().is(py::dtype::of<double>())) {
      throw py::value_error(name + ": expected a float64 array, got dtype " +
                            py::str(array.dtype()).cast<std::string>() +
                            " (convert it with .astype(numpy.float64) if that is meant)");
    }
    return py::reinterpret_borrow<py::array_t<double>>(object);
  }
  // Python numbers and (nested) lists or tuples of them; bools and strings are refused.
  const py::module_ numpy = py::module_::import("numpy");
  py::object converted;
  try {
    converted = numpy.attr("asarray")(object);
  } catch (const py::error_already_set&) {
    converted = py::none();
  }
  if (converted.is_none() || !py::isinstance<py::array>(converted)) {
    throw py::value_error(name + ": expected float64 numbers, got " +
                          py::repr(object).cast<std::string>());
  }
  const py::array array = converted.cast<py::array>();
  const char kind = array.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u') {
    throw py::value_error(name + ": expected numbers, got " +
                          py::repr(object).cast<std::string>().substr(0, 80));
  }
  return py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(array);
}

std::string ShapeText(const py::array& array) {
  std::ostringstream text;
  text << "(";
  for (py::ssize_t i = 0; i < array.ndim(); ++i) {
    if (i > 0) text << ", ";
    text << array.shape(i);
  }
  if (array.ndim() == 1) text << ",";
  text << ")";
  return text.str();
}

void CheckFinite(const py::array_t<double>& array, const std::string& name) {
  const py::ssize_t ndim = array.ndim();
  const py::ssize_t size = array.size();
  if (size == 0) return;
  // Walk by multi-index so that any strides work.
  std::vector<py::ssize_t> index(ndim, 0);
  const char* base = reinterpret_cast<const char*>(array.data());
  for (py::ssize_t flat = 0; flat < size; ++flat) {
    py::ssize_t offset = 0;
    for (py::ssize_t k = 0; k < ndim; ++k) offset += index[k] * array.strides(k);
    const double value = *reinterpret_cast<const double*>(base + offset);
    if (!std::isfinite(value)) {
      std::ostringstream where;
      where << "(";
      for (py::ssize_t k = 0; k < ndim; ++k) where << (k > 0 ? ", " : "") << index[k];
      where << (ndim == 1 ? ",)" : ")");
      throw py::value_error(name + ": expected finite values, got " +
                            (std::isnan(value) ? std::string("NaN") : std::string("Inf")) +
                            " at index " + where.str());
    }
    for (py::ssize_t k = ndim - 1; k >= 0; --k) {
      if (++index[k] < array.shape(k)) break;
      index[k] = 0;
    }
  }
}

namespace {

double At(const py::array_t<double>& array, py::ssize_t a, py::ssize_t b, py::ssize_t c) {
  const char* base = reinterpret_cast<const char*>(array.data());
  py::ssize_t offset = 0;
  const py::ssize_t ndim = array.ndim();
  const py::ssize_t idx[3] = {a, b, c};
  for (py::ssize_t k = 0; k < ndim; ++k) offset += idx[3 - ndim + k] * array.strides(k);
  return *reinterpret_cast<const double*>(base + offset);
}

double* MutableAt(py::array_t<double>* array, py::ssize_t a, py::ssize_t b, py::ssize_t c) {
  char* base = reinterpret_cast<char*>(array->mutable_data());
  py::ssize_t offset = 0;
  const py::ssize_t ndim = array->ndim();
  const py::ssize_t idx[3] = {a, b, c};
  for (py::ssize_t k = 0; k < ndim; ++k) offset += idx[3 - ndim + k] * array->strides(k);
  return reinterpret_cast<double*>(base + offset);
}

}  // namespace

Eigen::MatrixXd MatrixAt(const py::array_t<double>& array, py::ssize_t b) {
  const py::ssize_t rows = array.shape(array.ndim() - 2), cols = array.shape(array.ndim() - 1);
  Eigen::MatrixXd matrix(rows, cols);
  for (py::ssize_t i = 0; i < rows; ++i) {
    for (py::ssize_t j = 0; j < cols; ++j) matrix(i, j) = At(array, b, i, j);
  }
  return matrix;
}

Eigen::VectorXd VectorAt(const py::array_t<double>& array, py::ssize_t b) {
  const py::ssize_t n = array.shape(array.ndim() - 1);
  Eigen::VectorXd vector(n);
  for (py::ssize_t i = 0; i < n; ++i) vector(i) = At(array, 0, b, i);
  return vector;
}

void StoreMatrix(const Eigen::MatrixXd& matrix, py::ssize_t b, py::array_t<double>* out) {
  for (Eigen::Index i = 0; i < matrix.rows(); ++i) {
    for (Eigen::Index j = 0; j < matrix.cols(); ++j) *MutableAt(out, b, i, j) = matrix(i, j);
  }
}

void StoreVector(const Eigen::VectorXd& vector, py::ssize_t b, py::array_t<double>* out) {
  for (Eigen::Index i = 0; i < vector.size(); ++i) *MutableAt(out, 0, b, i) = vector(i);
}

py::array_t<double> NewArray(const std::vector<py::ssize_t>& shape) {
  py::array_t<double> array(shape);
  std::fill(array.mutable_data(), array.mutable_data() + array.size(), 0.0);
  return array;
}

}  // namespace ltldmp::python
