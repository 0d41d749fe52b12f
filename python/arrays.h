#pragma once
// Checked conversions between numpy arrays and the Eigen values of ltldmp, for the bindings.
// Inputs must be float64 numbers (numpy arrays of dtype float64, or Python numbers and nested
// lists of them); anything else, a wrong shape or a NaN/Inf raises ValueError naming the
// argument, what was expected and what was found. Values are always copied into Eigen's
// column-major storage, so a view of the caller's array is never kept.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <Eigen/Core>
#include <string>
#include <vector>

namespace ltldmp::python {

namespace py = pybind11;

// A float64 array from `object` (converting Python numbers and lists, never other dtypes).
// Throws py::value_error "<name>: expected float64 numbers, got ..." otherwise.
py::array_t<double> AsFloat64(const py::handle& object, const std::string& name);

// "(3, 100, 2)" for error messages.
std::string ShapeText(const py::array& array);

// Throws py::value_error "<name>: expected finite values, got NaN at index (i, j, k)" when
// `array` holds a NaN or infinity.
void CheckFinite(const py::array_t<double>& array, const std::string& name);

// The rows x cols matrix at batch index `b` of a (B, rows, cols) array, or the whole array
// when it is 2-D (b ignored).
Eigen::MatrixXd MatrixAt(const py::array_t<double>& array, py::ssize_t b);

// The vector at batch index `b` of a (B, n) array, or the whole (n,) array.
Eigen::VectorXd VectorAt(const py::array_t<double>& array, py::ssize_t b);

// Writes `matrix` into (B, rows, cols) array `out` at batch index `b` (or all of a 2-D out).
void StoreMatrix(const Eigen::MatrixXd& matrix, py::ssize_t b, py::array_t<double>* out);

// Writes `vector` into (B, n) array `out` at batch index `b` (or all of a 1-D out).
void StoreVector(const Eigen::VectorXd& vector, py::ssize_t b, py::array_t<double>* out);

// A new C-contiguous float64 array of `shape`, zero-filled.
py::array_t<double> NewArray(const std::vector<py::ssize_t>& shape);

}  // namespace ltldmp::python
