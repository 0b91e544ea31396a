#include "python_rhs.hpp"

#include <Python.h>

#include <algorithm>
#include <cstring>
#include <optional>
#include <string>

namespace py = pybind11;

namespace phase::python {
namespace {

std::string shapeText(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i)
    s += std::to_string(a.shape(i)) + (a.ndim() == 1 ? "," : i + 1 < a.ndim() ? ", " : "");
  return s + ")";
}

/// value as a float64 array; TypeError for complex or non-numeric values.
py::array_t<double> asDoubles(const py::handle& value, const char* what) {
  py::array a = py::array::ensure(value);
  if (!a) {
    throw py::type_error(std::string(what) + " must be an array of real numbers, got " +
                         std::string(py::str(py::type::handle_of(value).attr("__name__"))));
  }
  const char kind = a.dtype().kind();
  if (kind == 'c') {
    throw py::type_error(std::string(what) +
                         " is complex: phase integrates real systems only (split it into "
                         "real and imaginary parts)");
  }
  if (kind != 'f' && kind != 'i' && kind != 'u' && kind != 'b') {
    throw py::type_error(std::string(what) + " must be an array of real numbers, got dtype " +
                         std::string(py::str(a.dtype())));
  }
  return py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
}

/// A new 1-D float64 array holding x, made with NumPy's C API directly: pybind11's array_t
/// constructor builds shape and stride vectors and looks the dtype up at each call, a large part
/// of the cost of one call of f when f itself is cheap.
py::object newVector(std::span<const double> x) {
  const auto& api = py::detail::npy_api::get();
  const Py_intptr_t n = static_cast<Py_intptr_t>(x.size());
  PyObject* descr = api.PyArray_DescrFromType_(py::detail::npy_api::NPY_DOUBLE_);
  if (descr == nullptr) throw py::error_already_set();
  // NewFromDescr steals the reference to descr.
  PyObject* a =
      api.PyArray_NewFromDescr_(api.PyArray_Type_, descr, 1, &n, nullptr, nullptr, 0, nullptr);
  if (a == nullptr) throw py::error_already_set();
  std::copy(x.begin(), x.end(), reinterpret_cast<double*>(py::detail::array_proxy(a)->data));
  return py::reinterpret_steal<py::object>(a);
}

/// The common cases of f's result, a native float64 ndarray of shape (n,) or a list of n
/// floats: read in place.
/// False for anything else (readVector then converts it, or raises).
bool readFloat64Vector(PyObject* value, std::span<double> out) {
  const auto& api = py::detail::npy_api::get();
  if (PyList_CheckExact(value) || PyTuple_CheckExact(value)) {  // [float, ...]: SciPy allows it
    PyObject** items = PySequence_Fast_ITEMS(value);
    if (static_cast<std::size_t>(PySequence_Fast_GET_SIZE(value)) != out.size()) return false;
    for (std::size_t k = 0; k < out.size(); ++k) {
      if (!PyFloat_CheckExact(items[k])) return false;
    }
    for (std::size_t k = 0; k < out.size(); ++k)
      out[k] = PyFloat_AS_DOUBLE(items[k]);
    return true;
  }
  if (!api.PyArray_Check_(value)) return false;
  const auto* a = py::detail::array_proxy(value);
  const auto* d = py::detail::array_descriptor_proxy(a->descr);
  if (d->type_num != py::detail::npy_api::NPY_DOUBLE_ || d->byteorder == '>' || a->nd != 1 ||
      static_cast<std::size_t>(a->dimensions[0]) != out.size()) {
    return false;
  }
  const char* p = a->data;
  const auto stride = a->strides[0];
  for (double& v : out) {
    std::memcpy(&v, p, sizeof(double));
    p += stride;
  }
  return true;
}

}  // namespace

py::array_t<double> copyToArray(std::span<const double> x) {
  py::array_t<double> a(static_cast<py::ssize_t>(x.size()));
  std::copy(x.begin(), x.end(), a.mutable_data());
  return a;
}

void readVector(const py::handle& value, std::span<double> out, const char* what) {
  py::array_t<double> a = asDoubles(value, what);
  if (a.ndim() > 1 || static_cast<std::size_t>(a.size()) != out.size()) {
    throw py::value_error(std::string(what) + " has shape " + shapeText(a) + ", expected (" +
                          std::to_string(out.size()) + ",), the shape of y0");
  }
  std::copy(a.data(), a.data() + out.size(), out.begin());
}

void checkSignals() {
  if (PyErr_CheckSignals() != 0) throw py::error_already_set();
}

void SignalPoll::poll() {
  const auto now = std::chrono::steady_clock::now();
  if (now < next_) return;
  next_ = now + std::chrono::milliseconds(20);
  py::gil_scoped_acquire gil;
  checkSignals();
}

PythonRhsSystem::PythonRhsSystem(py::object f, py::tuple args, std::vector<double> y0,
                                 double direction, py::object jac, py::object sparsity)
    : f_(std::move(f)),
      args_(std::move(args)),
      jac_(std::move(jac)),
      state_(std::move(y0)),
      direction_(direction) {
  const std::size_t n = state_.size();
  pattern_.assign(n * n, 1);
  if (!sparsity.is_none()) {
    py::array_t<double> s = asDoubles(sparsity, "jac_sparsity");
    if (s.ndim() != 2 || static_cast<std::size_t>(s.shape(0)) != n ||
        static_cast<std::size_t>(s.shape(1)) != n) {
      throw py::value_error("jac_sparsity has shape " + shapeText(s) + ", expected (" +
                            std::to_string(n) + ", " + std::to_string(n) + ")");
    }
    for (std::size_t k = 0; k < n * n; ++k)
      pattern_[k] = s.data()[k] != 0 ? 1 : 0;
  }
  if (jac_.is_none()) return;
  hasJacobian_ = true;
  jacobianValues_.assign(n * n, 0.0);
  if (PyCallable_Check(jac_.ptr()) != 0) return;
  constantJacobian_ = true;
  py::array_t<double> J = asDoubles(jac_, "jac");
  if (J.ndim() != 2 || static_cast<std::size_t>(J.shape(0)) != n ||
      static_cast<std::size_t>(J.shape(1)) != n) {
    throw py::value_error("jac has shape " + shapeText(J) + ", expected (" + std::to_string(n) +
                          ", " + std::to_string(n) + ")");
  }
  std::copy(J.data(), J.data() + n * n, jacobianValues_.begin());
}

void PythonRhsSystem::getState(std::span<double> X) const {
  requireSize(X.size(), state_.size(), "getState");
  std::copy(state_.begin(), state_.end(), X.begin());
}

void PythonRhsSystem::setState(std::span<const double> X) {
  requireSize(X.size(), state_.size(), "setState");
  std::copy(X.begin(), X.end(), state_.begin());
}

void PythonRhsSystem::evaluateDerivatives(std::span<const double> X, double s,
                                          std::span<double> dXdt) const {
  requireSize(X.size(), state_.size(), "evaluateDerivatives (X)");
  requireSize(dXdt.size(), state_.size(), "evaluateDerivatives (dXdt)");
  // phase.solve_ivp holds the GIL while it integrates; a caller from C++ may not.
  std::optional<py::gil_scoped_acquire> gil;
  if (PyGILState_Check() == 0) gil.emplace();
  checkSignals();
  ++nfev_;
  // f(t, y, *args) by vectorcall: no argument tuple, no pybind11 argument collector.
  py::object t = py::reinterpret_steal<py::object>(PyFloat_FromDouble(direction_ * s));
  if (!t) throw py::error_already_set();
  py::object y = newVector(X);
  const auto extra = static_cast<std::size_t>(PyTuple_GET_SIZE(args_.ptr()));
  PyObject* small[8];
  std::vector<PyObject*> large;
  PyObject** argv = small;
  if (extra + 2 > 8) {
    large.resize(extra + 2);
    argv = large.data();
  }
  argv[0] = t.ptr();
  argv[1] = y.ptr();
  for (std::size_t k = 0; k < extra; ++k)
    argv[2 + k] = PyTuple_GET_ITEM(args_.ptr(), static_cast<Py_ssize_t>(k));
  py::object r =
      py::reinterpret_steal<py::object>(PyObject_Vectorcall(f_.ptr(), argv, extra + 2, nullptr));
  if (!r) throw py::error_already_set();
  if (!readFloat64Vector(r.ptr(), dXdt)) readVector(r, dXdt, "the value returned by fun");
  if (direction_ < 0) {
    for (double& v : dXdt)
      v = -v;
  }
}

Eigen::SparseMatrix<double> PythonRhsSystem::jacobianPattern() const {
  const auto n = static_cast<Eigen::Index>(state_.size());
  std::vector<Eigen::Triplet<double>> entries;
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) {
      if (pattern_[static_cast<std::size_t>(i * n + j)] != 0) entries.emplace_back(i, j, 1.0);
    }
  }
  Eigen::SparseMatrix<double> P(n, n);
  P.setFromTriplets(entries.begin(), entries.end());
  return P;
}

void PythonRhsSystem::jacobian(std::span<const double> X, double s,
                               Eigen::SparseMatrix<double>& J) const {
  const std::size_t n = state_.size();
  std::vector<double> values;  // not a hot loop: one Jacobian per several steps
  const std::vector<double>* source = &jacobianValues_;
  if (!constantJacobian_) {
    py::gil_scoped_acquire gil;
    checkSignals();
    ++njev_;
    py::object r = jac_(direction_ * s, copyToArray(X), *args_);
    py::array_t<double> a = asDoubles(r, "the value returned by jac");
    if (a.ndim() != 2 || static_cast<std::size_t>(a.shape(0)) != n ||
        static_cast<std::size_t>(a.shape(1)) != n) {
      throw py::value_error("the value returned by jac has shape " + shapeText(a) + ", expected (" +
                            std::to_string(n) + ", " + std::to_string(n) + ")");
    }
    values.assign(a.data(), a.data() + n * n);
    source = &values;
  }
  // d(-f)/dy in s = -t: the Jacobian changes sign with f.
  for (int k = 0; k < J.outerSize(); ++k) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(J, k); it; ++it) {
      it.valueRef() =
          direction_ *
          (*source)[static_cast<std::size_t>(it.row()) * n + static_cast<std::size_t>(it.col())];
    }
  }
}

}  // namespace phase::python
