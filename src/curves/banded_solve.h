#pragma once
// O(n) solvers for the spline systems; the right-hand sides are vectors.

#include "curves/types.h"

#include <vector>

namespace ct {

/// Solves a tridiagonal system: sub[i] x[i-1] + diag[i] x[i] + sup[i] x[i+1] = rhs[i]
/// (sub[0] and sup[n-1] unused) by the Thomas algorithm.
std::vector<Vec3> solveTridiagonal(std::vector<double> sub, std::vector<double> diag,
                                   std::vector<double> sup, std::vector<Vec3> rhs);

/// The cyclic variant (sub[0] couples x[n-1], sup[n-1] couples x[0]) via Sherman-Morrison.
std::vector<Vec3> solveCyclicTridiagonal(std::vector<double> sub, std::vector<double> diag,
                                         std::vector<double> sup, std::vector<Vec3> rhs);

}  // namespace ct
