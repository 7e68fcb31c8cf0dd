#pragma once
// The parts of the _gran extension module, one function per binding file.

#include <pybind11/pybind11.h>

namespace gran::python {

void bind_trajectory(pybind11::module_& m);           // trajectory_bindings.cpp
void bind_correlation(pybind11::module_& m);          // correlation_bindings.cpp
void bind_flow_field(pybind11::module_& m);           // flow_field_bindings.cpp
void bind_structure_factor(pybind11::module_& m);     // structure_factor_bindings.cpp
void bind_current_correlation(pybind11::module_& m);  // current_correlation_bindings.cpp
void bind_result_tables(pybind11::module_& m);        // result_table_bindings.cpp
void bind_trajectory_writer(pybind11::module_& m);    // trajectory_writer_bindings.cpp

}  // namespace gran::python
