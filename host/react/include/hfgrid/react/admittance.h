// The reactive controller of Connolly & Grupen 1993, §4: gradient descent plus an admittance
// term that turns a contact force into motion along the obstacle surface.
//
// Paper, eq. (10):  q_dot = K_grad grad(phi) + K_EQ A(q) w,
//   K_grad = 1 / (eps_grad + |grad phi|),  K_EQ = 1 / (eps_EQ + |<grad phi, w>|)   (eqs. 11-12),
//   A(q) w = -(grad phi x (grad phi x w))                                            (eqs. 13-15).
// By the vector triple product, a x (a x w) = a <a, w> - w |a|^2, so
//   A(q) w = (|grad phi|^2 I - grad phi grad phi^T) w,
// which is defined in any dimension: the n-D form used here (admittance_nd). It is orthogonal to
// grad phi: <grad phi, A w> = |grad phi|^2 <grad phi, w> - |grad phi|^2 <grad phi, w> = 0.
//
// Signs: the potential phi is 1 at obstacles and 0 at the goal, so the robot descends phi. The
// controller uses the unit descent direction g = -grad phi / |grad phi| taken from the planner's
// wide-exponent field (planning_field.h), because |grad phi| itself underflows far from the goal.
// With g, K_grad grad(phi) becomes g (the sign flipped to descend), and A w / |grad phi|^2 =
// (I - g g^T) w (the sign of grad phi drops out of the quadratic form), so
//   q_dot = g + K_EQ' (I - g g^T) w,   K_EQ' = 1 / (eps_EQ + |<g, w>|),
// with w the unit contact normal (pointing out of the obstacle, into free space). The robot's speed
// is then normalised to one step (the "up to normalisation" of the gains).
#pragma once

#include <array>
#include <span>
#include <vector>

namespace hfgrid {

/// (|a|^2 I - a a^T) w: the n-D admittance term (eq. 15 generalised). `a`, `w`, `out` have one size.
void admittance_nd(std::span<const double> a, std::span<const double> w, std::span<double> out);

/// -(a x (a x w)): eq. (15) as written in the paper, 3-D only.
std::array<double, 3> admittance_cross3(const std::array<double, 3>& a, const std::array<double, 3>& w);

/// The commanded velocity q_dot = g + (I - g g^T) w / (eps_eq + |<g, w>|) for a unit descent
/// direction g and a contact normal w (w = 0: no contact, q_dot = g). Not yet normalised.
std::vector<double> admittance_velocity(std::span<const double> g, std::span<const double> w, double eps_eq);

}  // namespace hfgrid
