// ltldmp.dmp.Dmp: rollouts of Dynamic Movement Primitives (one or a batch) with their
// gradients, and fits to demonstrations, through learn/dmp.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <map>
#include <memory>
#include <string>

#include "base/name_table.h"
#include "learn/dmp/dmp.h"
#include "python/arrays.h"
#include "python/bindings.h"

namespace ltldmp::python {
namespace {

namespace dmp = learn::dmp;

// Checks that `array` is (n,) or (B, n) for a vector argument, or (r, c) / (B, r, c) for a
// matrix one, with the given trailing sizes (-1: any); returns whether it is batched.
bool CheckShape(const py::array_t<double>& array, const std::string& name, int trailing_ndim,
                const std::vector<py::ssize_t>& trailing, const std::string& want) {
  const py::ssize_t ndim = array.ndim();
  bool ok = ndim == trailing_ndim || ndim == trailing_ndim + 1;
  for (int k = 0; ok && k < trailing_ndim; ++k) {
    const py::ssize_t expected = trailing[static_cast<size_t>(k)];
    if (expected >= 0 && array.shape(ndim - trailing_ndim + k) != expected) ok = false;
  }
  if (!ok) throw py::value_error(name + ": expected shape " + want + ", got " + ShapeText(array));
  return ndim == trailing_ndim + 1;
}

class PyDmp {
 public:
  PyDmp(int basis, const std::string& form, double dt, double tau, double alpha_x,
        double stiffness, double damping) {
    options_.basis = basis;
    options_.form = base::ValueOf(dmp::kDmpFormNames, form, "form");
    options_.dt = dt;
    options_.tau = tau;
    options_.alpha_x = alpha_x;
    options_.stiffness = stiffness;
    options_.damping = damping;
    options_.Validate();
  }

  int basis() const { return options_.basis; }
  std::string form() const { return std::string(base::NameOf(dmp::kDmpFormNames, options_.form)); }

  std::string Repr() const {
    return "ltldmp.dmp.Dmp(basis=" + std::to_string(options_.basis) + ", form='" + form() +
           "')";
  }

  py::array_t<double> Rollout(const py::handle& y0_in, const py::handle& goal_in,
                              const py::handle& weights_in, int samples) {
    const Inputs in = ReadInputs(y0_in, goal_in, weights_in, samples);
    const dmp::Dmp& d = ForSamples(samples);
    std::vector<py::ssize_t> shape{samples, in.dims};
    if (in.batched) shape.insert(shape.begin(), in.batch);
    py::array_t<double> out = NewArray(shape);
    for (py::ssize_t b = 0; b < in.count(); ++b) {
      const Eigen::MatrixXd rollout =
          d.Rollout<double>(in.Y0(b), in.Goal(b), in.Weights(b));
      StoreMatrix(rollout, b, &out);
    }
    return out;
  }

  py::dict RolloutGrad(const py::handle& y0_in, const py::handle& goal_in,
                       const py::handle& weights_in, const py::handle& d_rollout_in,
                       int samples) {
    const Inputs in = ReadInputs(y0_in, goal_in, weights_in, samples);
    const py::array_t<double> d_rollout = AsFloat64(d_rollout_in, "d_rollout");
    const bool batched = CheckShape(d_rollout, "d_rollout", 2, {samples, in.dims},
                                    in.batched ? "(B, T, D) like the rollout"
                                               : "(T, D) like the rollout");
    if (batched != in.batched || (batched && d_rollout.shape(0) != in.batch)) {
      throw py::value_error("d_rollout: expected the rollout's shape " +
                            std::string(in.batched ? "(B, T, D)" : "(T, D)") + ", got " +
                            ShapeText(d_rollout));
    }
    CheckFinite(d_rollout, "d_rollout");
    const dmp::Dmp& d = ForSamples(samples);
    std::vector<py::ssize_t> wshape{options_.basis, in.dims}, vshape{in.dims};
    if (in.batched) {
      wshape.insert(wshape.begin(), in.batch);
      vshape.insert(vshape.begin(), in.batch);
    }
    py::array_t<double> d_weights = NewArray(wshape), d_y0 = NewArray(vshape),
                        d_goal = NewArray(vshape);
    for (py::ssize_t b = 0; b < in.count(); ++b) {
      Eigen::MatrixXd dw;
      Eigen::VectorXd dy0, dg;
      d.RolloutAdjoint(in.Y0(b), in.Goal(b), in.Weights(b), MatrixAt(d_rollout, b), &dw, &dy0,
                       &dg);
      StoreMatrix(dw, b, &d_weights);
      StoreVector(dy0, b, &d_y0);
      StoreVector(dg, b, &d_goal);
    }
    py::dict out;
    out["weights"] = d_weights;
    out["y0"] = d_y0;
    out["goal"] = d_goal;
    return out;
  }

  py::array_t<double> Fit(const py::handle& demo_in, const std::string& method,
                          double regularization) {
    const py::array_t<double> demo = AsFloat64(demo_in, "demo");
    const bool batched = CheckShape(demo, "demo", 2, {-1, -1}, "(T, D) or (B, T, D)");
    CheckFinite(demo, "demo");
    const py::ssize_t samples = demo.shape(demo.ndim() - 2), dims = demo.shape(demo.ndim() - 1);
    if (samples < 2) {
      throw py::value_error("demo: expected at least 2 samples, got " + std::to_string(samples));
    }
    if (method != "least_squares" && method != "locally_weighted") {
      throw py::value_error("method: expected 'least_squares' or 'locally_weighted', got '" +
                            method + "'");
    }
    const dmp::Dmp& d = ForSamples(static_cast<int>(samples));
    std::vector<py::ssize_t> shape{options_.basis, dims};
    if (batched) shape.insert(shape.begin(), demo.shape(0));
    py::array_t<double> out = NewArray(shape);
    const py::ssize_t count = batched ? demo.shape(0) : 1;
    for (py::ssize_t b = 0; b < count; ++b) {
      const Eigen::MatrixXd m = MatrixAt(demo, b);
      StoreMatrix(method == "least_squares" ? d.FitLeastSquares(m, regularization)
                                            : d.FitLocallyWeighted(m),
                  b, &out);
    }
    return out;
  }

 private:
  struct Inputs {
    py::array_t<double> y0, goal, weights;
    bool batched = false;
    py::ssize_t batch = 1, dims = 0;
    py::ssize_t count() const { return batched ? batch : 1; }
    Eigen::VectorXd Y0(py::ssize_t b) const { return VectorAt(y0, batched ? b : 0); }
    Eigen::VectorXd Goal(py::ssize_t b) const { return VectorAt(goal, batched ? b : 0); }
    Eigen::MatrixXd Weights(py::ssize_t b) const { return MatrixAt(weights, batched ? b : 0); }
  };

  Inputs ReadInputs(const py::handle& y0_in, const py::handle& goal_in,
                    const py::handle& weights_in, int samples) const {
    if (samples < 2) {
      throw py::value_error("T: expected at least 2 samples, got " + std::to_string(samples));
    }
    Inputs in;
    in.y0 = AsFloat64(y0_in, "y0");
    in.goal = AsFloat64(goal_in, "goal");
    in.weights = AsFloat64(weights_in, "weights");
    const bool batched = CheckShape(in.y0, "y0", 1, {-1}, "(D,) or (B, D)");
    in.dims = in.y0.shape(in.y0.ndim() - 1);
    const std::string d = std::to_string(in.dims), n = std::to_string(options_.basis);
    const bool goal_batched =
        CheckShape(in.goal, "goal", 1, {in.dims}, batched ? "(B, " + d + ") like y0" : "(" + d + ",) like y0");
    const bool weights_batched =
        CheckShape(in.weights, "weights", 2, {options_.basis, in.dims},
                   batched ? "(B, " + n + ", " + d + ") (B, basis, D)" : "(" + n + ", " + d + ") (basis, D)");
    if (goal_batched != batched || weights_batched != batched) {
      throw py::value_error("y0, goal and weights must all be batched or all unbatched: got " +
                            ShapeText(in.y0) + ", " + ShapeText(in.goal) + ", " +
                            ShapeText(in.weights));
    }
    if (batched) {
      in.batch = in.y0.shape(0);
      if (in.goal.shape(0) != in.batch || in.weights.shape(0) != in.batch) {
        throw py::value_error("batch sizes differ: y0 " + ShapeText(in.y0) + ", goal " +
                              ShapeText(in.goal) + ", weights " + ShapeText(in.weights));
      }
    }
    in.batched = batched;
    CheckFinite(in.y0, "y0");
    CheckFinite(in.goal, "goal");
    CheckFinite(in.weights, "weights");
    return in;
  }

  // The C++ Dmp precomputes its responses for a number of samples; one is kept per T used.
  const dmp::Dmp& ForSamples(int samples) {
    auto it = by_samples_.find(samples);
    if (it == by_samples_.end()) {
      dmp::DmpOptions options = options_;
      options.samples = samples;
      it = by_samples_.emplace(samples, std::make_unique<dmp::Dmp>(options)).first;
    }
    return *it->second;
  }

  dmp::DmpOptions options_;
  std::map<int, std::unique_ptr<dmp::Dmp>> by_samples_;
};

}  // namespace

void BindDmp(py::module_& m) {
  const dmp::DmpOptions defaults;
  py::class_<PyDmp> cls(m, "Dmp", R"doc(
A Dynamic Movement Primitive per dimension, integrated with explicit Euler (docs/dmp.md).

    d = ltldmp.dmp.Dmp(basis=30, form="modified")
    Y = d.rollout(y0, goal, weights, T=100)      # (D,), (D,), (basis, D) -> (T, D)
    Y = d.rollout(y0, goal, weights)             # batched: (B, D), (B, D), (B, basis, D) -> (B, T, D)
    g = d.rollout_grad(y0, goal, weights, dL_dY) # dict: weights, y0, goal
    W = d.fit(demo)                              # (T, D) -> (basis, D), or (B, T, D) -> (B, basis, D)

form: "modified" (the authors' code: forcing term not scaled by goal - start) or "ijspeert"
(the paper's eq. 1-3).
)doc");
  cls.attr("__module__") = "ltldmp.dmp";
  cls.def(py::init<int, const std::string&, double, double, double, double, double>(),
           py::arg("basis") = defaults.basis, py::arg("form") = "modified",
           py::arg("dt") = defaults.dt, py::arg("tau") = defaults.tau,
           py::arg("alpha_x") = defaults.alpha_x, py::arg("stiffness") = defaults.stiffness,
           py::arg("damping") = defaults.damping)
      .def_property_readonly("basis", &PyDmp::basis, "Number of basis functions N.")
      .def_property_readonly("form", &PyDmp::form, "'modified' or 'ijspeert'.")
      .def("__repr__", &PyDmp::Repr)
      .def("rollout", &PyDmp::Rollout, py::arg("y0"), py::arg("goal"), py::arg("weights"),
           py::arg("T") = defaults.samples,
           "The rollout from y0 to goal with the given weights: (T, D), or (B, T, D) for a "
           "batch; the first sample is y0.")
      .def("rollout_grad", &PyDmp::RolloutGrad, py::arg("y0"), py::arg("goal"),
           py::arg("weights"), py::arg("d_rollout"), py::arg("T") = defaults.samples,
           "Gradients through a rollout: given d loss / d rollout shaped like the rollout, "
           "returns {'weights': ..., 'y0': ..., 'goal': ...} shaped like the inputs.")
      .def("fit", &PyDmp::Fit, py::arg("demo"), py::arg("method") = "least_squares",
           py::arg("regularization") = 1e-10,
           "Weights that reproduce a demonstration (T, D) or a batch (B, T, D), with y0 its "
           "first and goal its last sample: 'least_squares' (the exact minimiser of the "
           "squared imitation loss, with a tiny ridge) or 'locally_weighted' (Schaal's LWR).");
}

}  // namespace ltldmp::python
