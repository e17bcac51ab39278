#!/usr/bin/env python3
"""A second implementation of the transfer-function loop of docs/plants.md, written from that page
(not from the C++ code), to check the library's costs on plants by methods of its own:

  exact_ode       integer-order plant and controller: the closed loop as one state-space ODE
                  (controllable canonical realisations of G and C, the criteria as three more
                  states), classical RK4 with a fifth of the
                  library's step, reduced to divide the dead time, the delayed plant input interpolated by quintic
                  Lagrange polynomials that never straddle the step at t = 0 (the method of steps),
                  the actuator clip applied at every stage; its error is ~1e-10.
  mittag_leffler  K/(T s^1/2 + 1) under a proportional controller, no dead time: the closed loop
                  is c/((T/(1+K Kp)) s^1/2 + 1), whose step response is
                  c (1 − E_1/2(−λ t^1/2)) with E_1/2(−x) = exp(x²) erfc(x), λ = (1 + K Kp)/T.
  gl_richardson   anything else: the first-order Grünwald–Letnikov discretisation of every operator
                  (weights of (1 − ζ)^α, the steps sampled as plain 1, no correction at the jump) at
                  2 and 4 times finer than the library's step, Richardson-extrapolated for its first
                  order: 2 I(h/4) − I(h/2).

    plant_model.py CASES.json

reads the cases (tests/independent/plant_cases.json: plant as term lists with its dead time and
limits, controller form, gains, derivative filter, task, optional horizon) and prints, as JSON on
stdout, each case's grid by docs/plants.md's default rule and its IAE, ISE and effort by its method.
The criteria are the trapezoidal integrals over [0, horizon] of |e|, e² and u² with the right limits
at t = 0⁺. Needs NumPy (Debian python3-numpy).
"""
import json
import math
import sys

import numpy as np

DEFAULT_STEPS = 4000
HORIZON_TIME_SCALES = 20.0


# ---- the grid (docs/plants.md, "Time grid") ------------------------------------------------------

def time_scale(plant):
    den = plant["denominator"]
    low = min(den, key=lambda t: t[1])
    dynamics = 0.0
    for c, p in den:
        if p > low[1]:
            dynamics = max(dynamics, abs(c / low[0]) ** (1.0 / (p - low[1])))
    scale = dynamics + plant["delay_s"]
    return scale if scale > 0 else 1.0


def default_grid(plant, horizon):
    """(h, steps): horizon/4000, reduced to L/m for the smallest whole m; steps rounded up."""
    if horizon is None:
        horizon = HORIZON_TIME_SCALES * time_scale(plant)
    h = horizon / DEFAULT_STEPS
    L = plant["delay_s"]
    if L > 0:
        h = L / math.ceil(L / h - 1e-9)
    return h, max(1, math.ceil(horizon / h - 1e-9))


# ---- criteria ------------------------------------------------------------------------------------

def trapezoid(values, h):
    return h * (np.sum(values) - 0.5 * values[0] - 0.5 * values[-1])


def criteria(e, u, h):
    e = np.asarray(e)
    u = np.asarray(u)
    return {"iae": trapezoid(np.abs(e), h), "ise": trapezoid(e * e, h), "effort": trapezoid(u * u, h)}


# ---- the loop's inputs ----------------------------------------------------------------------------

def steps_of(case):
    """(r, d) after t = 0: the unit step of the task's signal."""
    return (1.0, 0.0) if case["task"] == "setpoint" else (0.0, 1.0)


def limits_of(plant):
    low, high = plant.get("u_min"), plant.get("u_max")
    return (-math.inf if low is None else low), (math.inf if high is None else high)


# ---- exact_ode -----------------------------------------------------------------------------------

def polynomial(terms):
    """Coefficients, highest power first, of a polynomial with whole exponents."""
    degree = int(max(p for _, p in terms))
    c = [0.0] * (degree + 1)
    for coefficient, p in terms:
        assert p == int(p), "exact_ode needs whole exponents"
        c[degree - int(p)] += coefficient
    return c


def realisation(num, den):
    """(A, B, C, D) of num/den (proper), controllable canonical form, as Python lists."""
    num = list(num)
    den = list(den)
    lead = den[0]
    den = [x / lead for x in den]
    num = [x / lead for x in num]
    n = len(den) - 1
    num = [0.0] * (n + 1 - len(num)) + num
    D = num[0]
    rest = [num[i] - D * den[i] for i in range(n + 1)]  # strictly proper remainder
    A = [[0.0] * n for _ in range(n)]
    for i in range(n - 1):
        A[i][i + 1] = 1.0
    for j in range(n):
        A[n - 1][j] = -den[n - j]
    B = [0.0] * (n - 1) + [1.0] if n > 0 else []
    C = [rest[n - j] for j in range(n)]
    return A, B, C, D


def rational_controller(case):
    """C(s) = Nc(s)/Dc(s) with whole orders (a = b = nu = 1 or unused terms zero)."""
    g = case["gains"]
    tf = case.get("derivative_filter_s")
    if case["form"] == "fopid":
        Kp, Ki, Kd, a, b = g
        assert (Ki == 0 or a == 1) and (Kd == 0 or b == 1)
        if tf is None:
            assert Kd == 0, "exact_ode needs a filtered derivative"
            return np.polyadd([Kp, 0.0], [Ki]), [1.0, 0.0]
        # (Kp s (Tf s + 1) + Ki (Tf s + 1) + Kd s²) / (s (Tf s + 1))
        num = np.polyadd(np.polyadd(np.polymul([Kp, 0.0], [tf, 1.0]), np.polymul([Ki], [tf, 1.0])), [Kd, 0.0, 0.0])
        return list(num), [tf, 1.0, 0.0]
    Kp, Ti, Td, nu, N = g
    assert nu == 1
    return list(np.polymul([Kp * Ti, Kp], [Td, 1.0])), list(np.polymul([Ti, 0.0], [Td / N, 1.0]))


def lagrange(samples, h, t, points=6):
    """The stored signal at t >= 0 by a quintic through 6 samples at or after t = 0 (right limit)."""
    k = int(math.floor(t / h + 1e-12))
    first = max(0, min(k - points // 2 + 1, len(samples) - points))
    xs = [(first + i) * h for i in range(points)]
    value = 0.0
    for i in range(points):
        w = 1.0
        for j in range(points):
            if j != i:
                w *= (t - xs[j]) / (xs[i] - xs[j])
        value += w * samples[first + i]
    return value


def exact_ode(case, h_lib, steps_lib):
    plant = case["plant"]
    Ap, Bp, Cp, Dp = realisation(polynomial(plant["numerator"]), polynomial(plant["denominator"]))
    assert Dp == 0.0, "exact_ode needs a strictly proper plant"
    Ac, Bc, Cc, Dc = realisation(*rational_controller(case))
    n_p, n_c = len(Ap), len(Ac)
    L = plant["delay_s"]
    horizon = h_lib * steps_lib
    h = h_lib / 5  # RK4's error (h/τ)^4 is then ~1e-11
    if L > 0:
        h = L / math.ceil(L / h - 1e-9)
    steps = int(round(horizon / h))
    m = int(round(L / h))
    r, d = steps_of(case)
    low, high = limits_of(plant)
    v_samples = []  # v = u + d at the grid points (v(0) its right limit)

    def delayed(t, end_of_step):
        # At the end of an RK4 step the integrand's left limit: the delayed step has not arrived
        # at t = L itself.
        tau = t - L
        if tau < 0 or (end_of_step and tau < 1e-9 * h):
            return 0.0
        if m == 0:
            return None  # no dead time: the current input, computed from the state
        return lagrange(v_samples, h, tau)

    def control(x):
        y = sum(Cp[j] * x[j] for j in range(n_p))
        e = r - y
        xc = x[n_p:]
        u = sum(Cc[j] * xc[j] for j in range(n_c)) + Dc * e
        return e, min(max(u, low), high), y

    # The state: plant, controller, then the running integrals of |e|, e² and u² (the criteria,
    # integrated by RK4 with the loop rather than by a quadrature of samples).
    n_x = n_p + n_c

    def derivative(x, t, end_of_step=False):
        e, u, _ = control(x)
        vd = delayed(t, end_of_step)
        if vd is None:
            vd = u + d
        xp, xc = x[:n_p], x[n_p:n_x]
        dxp = [sum(Ap[i][j] * xp[j] for j in range(n_p)) + Bp[i] * vd for i in range(n_p)]
        dxc = [sum(Ac[i][j] * xc[j] for j in range(n_c)) + Bc[i] * e for i in range(n_c)]
        return dxp + dxc + [abs(e), e * e, u * u]

    x = [0.0] * (n_x + 3)
    for k in range(steps + 1):
        e, u, _ = control(x)
        v_samples.append(u + d)
        if k == steps:
            break
        t = k * h
        k1 = derivative(x, t)
        k2 = derivative([x[i] + 0.5 * h * k1[i] for i in range(len(x))], t + 0.5 * h)
        k3 = derivative([x[i] + 0.5 * h * k2[i] for i in range(len(x))], t + 0.5 * h)
        k4 = derivative([x[i] + h * k3[i] for i in range(len(x))], t + h, end_of_step=True)
        x = [x[i] + h / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]) for i in range(len(x))]
    return {"iae": x[n_x], "ise": x[n_x + 1], "effort": x[n_x + 2]}


# ---- mittag_leffler ------------------------------------------------------------------------------

def erfcx(x):
    """exp(x²) erfc(x) for x >= 0."""
    if x < 25.0:
        return math.exp(x * x) * math.erfc(x)
    inverse = 1.0 / (x * x)
    return (1.0 - 0.5 * inverse + 0.75 * inverse * inverse) / (x * math.sqrt(math.pi))


def mittag_leffler(case, h_lib, steps_lib):
    plant = case["plant"]
    (K, zero), = plant["numerator"]
    den = {p: c for c, p in plant["denominator"]}
    assert zero == 0 and set(den) == {0.5, 0.0} and plant["delay_s"] == 0
    T, one = den[0.5], den[0.0]
    K, T = K / one, T / one
    Kp, Ki, Kd = case["gains"][:3]
    assert case["form"] == "fopid" and Ki == 0 and Kd == 0
    lam = (1.0 + K * Kp) / T
    horizon = h_lib * steps_lib
    # y = c (1 − E(−λ √t)), on u = √t (dt = 2u du): a smooth integrand, Simpson on 20 000 intervals.
    if case["task"] == "setpoint":
        c = K * Kp / (1.0 + K * Kp)

        def error(t):
            return 1.0 - c * (1.0 - erfcx(lam * math.sqrt(t)))

        def control_input(t):
            return Kp * error(t)
    else:
        c = K / (1.0 + K * Kp)

        def error(t):
            return -c * (1.0 - erfcx(lam * math.sqrt(t)))

        def control_input(t):
            return Kp * error(t)
    intervals = 20000
    top = math.sqrt(horizon)
    du = top / intervals
    sums = {"iae": 0.0, "ise": 0.0, "effort": 0.0}
    for i in range(intervals + 1):
        w = 1 if i in (0, intervals) else (4 if i % 2 else 2)
        u = i * du
        t = u * u
        e = error(t)
        q = control_input(t)
        jac = 2.0 * u
        sums["iae"] += w * abs(e) * jac
        sums["ise"] += w * e * e * jac
        sums["effort"] += w * q * q * jac
    return {k: v * du / 3.0 for k, v in sums.items()}


# ---- gl_richardson -------------------------------------------------------------------------------

def gl_weights(alpha, n):
    """Coefficients of (1 − ζ)^alpha."""
    w = np.ones(n)
    if n > 1:
        j = np.arange(1, n)
        w[1:] = np.cumprod(1.0 - (alpha + 1.0) / j)
    return w


def gl_polynomial(terms, h, n):
    out = np.zeros(n)
    for c, p in terms:
        out += c * h ** (-p) * gl_weights(p, n)
    return out


def trimmed(kernel):
    """The kernel without its trailing exact zeros (a whole-order stencil), at least one tap."""
    nonzero = np.nonzero(kernel)[0]
    return kernel[: (nonzero[-1] + 1 if len(nonzero) else 1)]


def past(kernel, history, k):
    """Σ_{j=1..} kernel_j history_{k−j} over the kernel's taps and the samples before k."""
    taps = min(k, len(kernel) - 1)
    if taps <= 0:
        return 0.0
    return float(np.dot(kernel[1:taps + 1], history[k - 1:k - taps - 1 if k - taps - 1 >= 0 else None:-1]))


def gl_controller(case, h, n):
    """Weights (A on e, B on u) of the controller, first-order GL."""
    g = case["gains"]
    delta = np.zeros(n)
    delta[0] = 1.0
    backward = np.zeros(n)  # s → (1 − ζ)/h
    backward[0], backward[1] = 1.0 / h, -1.0 / h
    if case["form"] == "fopid":
        Kp, Ki, Kd, a, b = g
        pi = Kp * delta + Ki * h ** a * gl_weights(-a, n)
        derivative = Kd * h ** (-b) * gl_weights(b, n)
        tf = case.get("derivative_filter_s")
        if tf is None:
            return pi + derivative, delta
        filt = tf * backward + delta
        return np.convolve(pi, filt)[:n] + derivative, filt
    Kp, Ti, Td, nu, N = g
    lead = h ** (-nu) * gl_weights(nu, n)
    A = Kp * np.convolve(Ti * backward + delta, Td * lead + delta)[:n]
    B = np.convolve(Ti * backward, Td / N * lead + delta)[:n]
    return A, B


def gl_run(case, h, steps):
    plant = case["plant"]
    n = steps + 1
    P = trimmed(gl_polynomial(plant["denominator"], h, n))
    Q = trimmed(gl_polynomial(plant["numerator"], h, n))
    A, B = (trimmed(k) for k in gl_controller(case, h, n))
    m = int(round(plant["delay_s"] / h))
    r, d = steps_of(case)
    low, high = limits_of(plant)
    e = np.zeros(n)
    u = np.zeros(n)
    v = np.zeros(n)
    y = np.zeros(n)
    for k in range(n):
        # Σ_{j≥1} of each kernel against the past (index k − j), newest first.
        past_y, past_e, past_u = past(P, y, k), past(A, e, k), past(B, u, k)
        if m > 0:
            i = k - m  # the delayed input's newest index
            known = Q[0] * v[i] + past(Q, v, i) if i >= 0 else 0.0
            y[k] = (known - past_y) / P[0]
            e[k] = r - y[k]
            u[k] = min(max((A[0] * e[k] + past_e - past_u) / B[0], low), high)
        else:
            past_v = past(Q, v, k)
            # y = g (u + d) + c, u = (A0 (r − y) + past_e − past_u) / B0 before the clip.
            g, c = Q[0] / P[0], (past_v - past_y) / P[0]
            raw = (A[0] * (r - g * d - c) + past_e - past_u) / (B[0] + A[0] * g)
            u[k] = min(max(raw, low), high)
            y[k] = g * (u[k] + d) + c
            e[k] = r - y[k]
        v[k] = u[k] + d
    return criteria(e, u, h)


def gl_richardson(case, h_lib, steps_lib):
    coarse = gl_run(case, h_lib / 2, 2 * steps_lib)
    fine = gl_run(case, h_lib / 4, 4 * steps_lib)
    return {k: 2.0 * fine[k] - coarse[k] for k in fine}


METHODS = {"exact_ode": exact_ode, "mittag_leffler": mittag_leffler, "gl_richardson": gl_richardson}


def main():
    with open(sys.argv[1]) as f:
        cases = json.load(f)["cases"]
    out = []
    for case in cases:
        if len(sys.argv) > 2 and case["name"] not in sys.argv[2:]:
            continue
        h, steps = default_grid(case["plant"], case.get("horizon_s"))
        values = METHODS[case["method"]](case, h, steps)
        out.append({"name": case["name"], "method": case["method"], "sample_time_s": h, "steps": steps, **values})
    json.dump({"cases": out}, sys.stdout, indent=1)
    sys.stdout.write("\n")


if __name__ == "__main__":
    main()
