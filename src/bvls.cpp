// src/bvls.cpp -- library instantiation of the bounded least-squares solver
// declared in ftforce/bvls.hpp.  Depends only on that header (Eigen + std).

// GCC 12 reports -Wmaybe-uninitialized false positives inside Eigen 3.4's
// blocked Householder code (instantiated, never executed at these sizes).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#include "ftforce/bvls.hpp"

namespace ftforce::bvls {
namespace {
// Private tag: the library's instantiation has internal linkage, so it can
// never be merged with a test's instantiation compiled under different Eigen
// debug / malloc-guard macros.
struct LibraryTag {};
}  // namespace

Status solve(const Problem& problem, const Vector& x0, const Bound* warm_active, Workspace& workspace,
             Result& result, int max_iterations) noexcept {
  return detail::solve_impl<LibraryTag>(problem, x0, warm_active, workspace, result, max_iterations);
}

Status solve_box(const Problem& problem, const Bound* warm_active, Workspace& workspace, Result& result,
                 int max_iterations) noexcept {
  return detail::solve_box_impl<LibraryTag>(problem, warm_active, workspace, result, max_iterations);
}

}  // namespace ftforce::bvls
