#pragma once
// Second-order convolution quadrature (Lubich's fractional BDF2) for the operators s^α of a
// transfer-function loop (docs/plants.md, "Discretisation").
//
// A linear operator with Laplace symbol K(s) acting on a signal sampled at step h from rest at
// t = 0 is replaced by the convolution whose weights are the power-series coefficients of
// K(δ(ζ)/h), with the generating function of the second-order backward differentiation formula
//
//   δ(ζ) = (1 − ζ) + (1 − ζ)²/2 = (3 − ζ)(1 − ζ)/2.
//
// For K(s) = s^α (α > 0 a derivative, α < 0 an integral, α = 0 the identity) the weights are
// h^−α c_j(α), c_j(α) the coefficients of δ(ζ)^α: for a whole α ≥ 0 a finite stencil of 2α + 1
// taps (α = 1: (3/2, −2, 1/2), the BDF2 derivative), otherwise an infinite sequence decaying like
// j^−α−1 (the full memory). Products of symbols are convolutions of weights, so a rational or
// fractional transfer function N(s)/D(s) is simulated exactly as the recursion
// Σ_k D_k y_{n−k} = Σ_k N_k x_{n−k} with D_k, N_k the weights of D and N (CQ is an algebra
// homomorphism). The method is of order 2 for signals that start smoothly; a unit step is
// sampled as 1/2 at t = 0 (the mean of its jump), which keeps order 2 for step responses
// (docs/plants.md).
//
// bdf2_weights uses J.C.P. Miller's recurrence for the powers of a polynomial, O(count) per
// order; its parasitic solution decays like 3^−j, so the recurrence is stable (it agrees with the
// convolution of the two Grünwald–Letnikov factors (1 − ζ)^α (1 − ζ/3)^α to ~1e-13 relative,
// tests/control/convolution_quadrature_test.cpp).
#include <complex>
#include <cstddef>
#include <vector>

namespace fopid {

// c_0 … c_{count−1} of δ(ζ)^α. For a whole α ≥ 0 the taps from 2α + 1 on are exactly 0.
std::vector<double> bdf2_weights(double alpha, std::size_t count);

// How many taps of δ(ζ)^α can be nonzero within `count`: min(2α + 1, count) for a whole
// α ≥ 0, `count` otherwise.
std::size_t bdf2_stencil_length(double alpha, std::size_t count);

// The weights of the operator s^α at step h: h^−α c_j(α), j < count.
std::vector<double> bdf2_operator_weights(double alpha, double step_s, std::size_t count);

// δ(e^{−jωh})/h: the point of the s-plane at which a discretised operator's symbol is evaluated
// to give its frequency response at ω (rad/s, 0 < ω ≤ π/h): the CQ of K(s) has the discrete
// frequency response K(bdf2_symbol(ω, h)) (principal powers: the symbol lies in the closed right
// half-plane). It tends to jω as ωh → 0, with a relative error of order (ωh)².
std::complex<double> bdf2_symbol(double omega_rad_s, double step_s);

}  // namespace fopid
