#include "python/errors.h"

#include <exception>
#include <string>

#include "base/input_error.h"
#include "sim/mujoco_model.h"

namespace ltldmp::python {

void RegisterErrorTranslation() {
  pybind11::register_exception_translator([](std::exception_ptr error) {
    try {
      if (error) std::rethrow_exception(error);
    } catch (const base::UsageError& e) {
      PyErr_SetString(PyExc_RuntimeError, e.what());
    } catch (const base::InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const sim::MujocoError& e) {
      PyErr_SetString(PyExc_RuntimeError, (std::string("MuJoCo: ") + e.what()).c_str());
    }
    // Other exceptions leave this function and reach pybind11's translators.
  });
}

}  // namespace ltldmp::python
