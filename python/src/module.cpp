// The extension module mcnn._mcnn; the Python package `mcnn` (python/mcnn) re-exports its submodules.
#include "bindings.hpp"

PYBIND11_MODULE(_mcnn, m) {
  m.doc() = "mcnn: Modular Cerebellar-like Neural Networks for adaptive robot control (C++ core).";
  m.attr("__version__") = MCNN_VERSION;
  mcnn::python::bind_io(m);
  mcnn::python::bind_learning(m);
  mcnn::python::bind_cerebellum(m);
  mcnn::python::bind_control(m);
  mcnn::python::bind_plants(m);
  mcnn::python::bind_experiments(m);
}
