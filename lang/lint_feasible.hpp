#pragma once
// The feasible states of a model as a BDD: the built-in exclusions of docs/language.md and every
// `never`. Same definition as reference_feasible() (reference.cpp), symbolically.
#include "lint_bdd.hpp"
#include "model.hpp"

namespace sbs {

/// The set of feasible state vectors of `m`; `mgr` has one variable per declared state.
lint_bdd::node lint_feasible(const model& m, lint_bdd::manager& mgr);

}  // namespace sbs
