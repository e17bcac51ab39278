#!/usr/bin/env python3
"""The closed loop of docs/model.md, written from that page alone (not from the C++ code), to check
the tool's costs against a second implementation: §1 (robot, reduced dynamics, clip, disturbance),
§2 (the paper's computed-torque law with full-memory Grünwald–Letnikov operators), §3 (classic RK4,
n_sub steps a sample), §4 (circle, lemniscate and segment references), §5 (IAE, ISE, ITAE, ITSE with
the error cap and the divergence rule, and the channel weights), §9 (the offset-point law) and §11 (the
derivative filter, the latency, the torque-rate limit). Standard library only.

    fopid_model.py RESULT.json [--tolerance 1e-3]

re-computes the costs of the result's Table-1 optimum, its initial point and the paper's gains on
the scenarios the result records (their definitions as run: robot, limit, start, horizon,
reference, disturbance) with its criterion, error cap, channel weights, controller and loop elements, prints each beside the cost
the tool recorded with their relative difference, and exits 1 if one exceeds its tolerance
(--tolerance for a row whose runs converge, --diverged-tolerance for one where a run diverges). Only full-memory GL (`gl`, or `gl_fft`: the same sum) and a nominal (not robust) result
are modelled.
"""
import argparse
import json
import math
import operator
import sys


def reference_function(ref):
    """t -> (q, dq, ddq), each [x, y, theta], as docs/model.md §4 defines them."""
    kind = ref["type"]
    if kind == "circle":
        cx, cy, radius = ref["center_x_m"], ref["center_y_m"], ref["radius_m"]
        rate, phase = ref["rate_rad_s"], ref["phase_rad"]
        turn = math.copysign(math.pi / 2, rate)

        def circle(t):
            angle = rate * t + phase
            c, s = math.cos(angle), math.sin(angle)
            return ([cx + radius * c, cy + radius * s, angle + turn],
                    [-radius * rate * s, radius * rate * c, rate],
                    [-radius * rate * rate * c, -radius * rate * rate * s, 0.0])
        return circle
    if kind == "lemniscate":
        cx, cy = ref["center_x_m"], ref["center_y_m"]
        ax, ay, w = ref["amplitude_x_m"], ref["amplitude_y_m"], 2 * math.pi / ref["period_s"]

        def lemniscate(t):
            s1, c1, s2, c2 = math.sin(w * t), math.cos(w * t), math.sin(2 * w * t), math.cos(2 * w * t)
            x1, x2, x3 = ax * w * c1, -ax * w * w * s1, -ax * w * w * w * c1
            y1, y2, y3 = 2 * w * ay * c2, -4 * w * w * ay * s2, -8 * w * w * w * ay * c2
            # θ = atan2(y', x'), θ' = N / D, θ'' = (N' D − N D') / D².
            n, d = x1 * y2 - y1 * x2, x1 * x1 + y1 * y1
            n1, d1 = x1 * y3 - y1 * x3, 2 * (x1 * x2 + y1 * y2)
            return ([cx + ax * s1, cy + ay * s2, math.atan2(y1, x1)],
                    [x1, y1, n / d],
                    [x2, y2, (n1 * d - n * d1) / (d * d)])
        return lemniscate
    if kind == "segments":
        # Each segment's start time and start pose, the unicycle integrated in closed form.
        pieces = []
        t0, x, y, th = 0.0, ref["start"]["x_m"], ref["start"]["y_m"], ref["start"]["theta_rad"]
        for seg in ref["segments"]:
            v, w, duration = seg["v_m_s"], seg["omega_rad_s"], seg["duration_s"]
            pieces.append((t0, x, y, th, v, w))
            x, y, th = unicycle(x, y, th, v, w, duration)
            t0 += duration

        def segments(t):
            piece = pieces[0]
            for p in pieces:  # at a knot the new segment applies; after the last it goes on
                if t >= p[0]:
                    piece = p
            start, x0, y0, th0, v, w = piece
            xd, yd, thd = unicycle(x0, y0, th0, v, w, t - start)
            c, s = math.cos(thd), math.sin(thd)
            return [xd, yd, thd], [v * c, v * s, w], [-v * w * s, v * w * c, 0.0]
        return segments
    raise ValueError("unknown reference type " + kind)


def unicycle(x, y, th, v, w, tau):
    if w == 0.0:
        return x + v * tau * math.cos(th), y + v * tau * math.sin(th), th
    th1 = th + w * tau
    return x + v / w * (math.sin(th1) - math.sin(th)), y - v / w * (math.cos(th1) - math.cos(th)), th1


def gl_weights(alpha, n):
    w = [1.0] * n
    for j in range(1, n):
        w[j] = w[j - 1] * (1.0 - (alpha + 1.0) / j)
    return w


def wrap(angle):
    """To (−π, π]."""
    a = math.remainder(angle, 2 * math.pi)
    return math.pi if a == -math.pi else a


def simulate(scenario, gains, criterion="iae", error_cap=10.0, controller="paper", lookahead_m=0.2,
             derivative_filter_s=0.0, latency_samples=0, torque_rate_limit_N_m_s=None, channel_weights=(1.0, 1.0, 1.0)):
    """The cost of one scenario (a dict in the scenario file format) for gains (Kp, Ki, Kd, a, b), with
    the loop elements of docs/model.md §11 (derivative filter, latency, torque-rate limit) and the
    channel weights of §5."""
    robot = scenario["robot"]
    m, inertia, half_axle = robot["mass_kg"], robot["inertia_kg_m2"], robot["half_axle_m"]
    radius, d, tau_max = robot["wheel_radius_m"], robot["cg_offset_m"], robot.get("tau_max_N_m")
    T0, n_sub = scenario["sample_time_s"], scenario["substeps"]
    samples = round(scenario["horizon_s"] / T0)
    reference = reference_function(scenario["reference"])
    dist = scenario["disturbance"]
    if dist["type"] == "sinusoid":
        amp_r, amp_l = dist["amplitude_right_N_m"], dist["amplitude_left_N_m"]
        dist_w, dist_phase = dist["frequency_rad_s"], dist["phase_rad"]

        def disturbance(t):
            s = math.sin(dist_w * t + dist_phase)
            return amp_r * s, amp_l * s
    else:
        def disturbance(t):
            return 0.0, 0.0

    kp, ki, kd, a, b = gains
    wi, wd = gl_weights(-a, samples), gl_weights(b, samples)
    filtered = derivative_filter_s > 0
    if filtered:  # §11: the derivative term summed apart and low-passed
        kernel = [ki * T0 ** a * wi[j] for j in range(samples)]
        derivative_kernel = [kd * T0 ** (-b) * wd[j] for j in range(samples)][::-1]
        pole, gain = derivative_filter_s / (derivative_filter_s + T0), T0 / (derivative_filter_s + T0)
        smoothed = [0.0, 0.0, 0.0]
    else:
        kernel = [ki * T0 ** a * wi[j] + kd * T0 ** (-b) * wd[j] for j in range(samples)]
    kernel[0] += kp
    reversed_kernel = kernel[::-1]  # u_k = Σ_i reversed_kernel[N−1−k+i] e_i, i = 0 … k
    computed, applied = [], (0.0, 0.0)  # §11: torques in flight, the last applied
    channels = 3 if controller == "paper" else 2
    history = [[] for _ in range(channels)]

    start = scenario["start"]
    state = [start["x_m"], start["y_m"], start["theta_rad"], start.get("v_m_s", 0.0), start.get("omega_rad_s", 0.0)]
    weight = {"iae": lambda t, e: abs(e), "ise": lambda t, e: e * e,
              "itae": lambda t, e: t * abs(e), "itse": lambda t, e: t * e * e}[criterion]
    cost = 0.0

    def rates(s, tau_r, tau_l):
        _, _, th, v, w = s
        # A diverging run may overflow inside a sample; the next sample's test then stops it.
        c, s = (math.cos(th), math.sin(th)) if math.isfinite(th) else (math.nan, math.nan)
        return [v * c, v * s, w,
                (tau_r + tau_l) / (radius * m) - d * w * w,
                (half_axle * (tau_r - tau_l) / radius + m * d * v * w) / inertia]

    for k in range(samples):
        t = k * T0
        q, dq, ddq = reference(t)
        x, y, th, v, w = state
        e = [q[0] - x, q[1] - y, wrap(q[2] - th) if math.isfinite(th) else math.nan]
        if not all(math.isfinite(z) for z in state) or e[0] * e[0] + e[1] * e[1] > error_cap * error_cap:
            cost += T0 * sum(sum(channel_weights) * weight(j * T0, error_cap) for j in range(k, samples))
            return cost, True
        cost += T0 * sum(w * weight(t, min(abs(ec), error_cap)) for w, ec in zip(channel_weights, e))

        c, s = math.cos(th), math.sin(th)
        if controller == "paper":
            fed = e
        else:
            l = lookahead_m
            cd, sd = math.cos(q[2]), math.sin(q[2])
            fed = [q[0] + l * cd - (x + l * c), q[1] + l * sd - (y + l * s)]
        u = []
        for ch in range(channels):
            history[ch].append(fed[ch])
            u.append(sum(map(operator.mul, reversed_kernel[samples - 1 - k:], history[ch])))
            if filtered:
                derivative = sum(map(operator.mul, derivative_kernel[samples - 1 - k:], history[ch]))
                smoothed[ch] = pole * smoothed[ch] + gain * derivative
                u[ch] += smoothed[ch]
        if controller == "paper":
            acc = [ddq[i] + u[i] for i in range(3)]
            force = m * (c * acc[0] + s * acc[1]) + m * d * w * w
            moment = m * d * (s * acc[0] - c * acc[1]) + inertia * acc[2]
        else:
            l = lookahead_m
            cd, sd, w_d2 = math.cos(q[2]), math.sin(q[2]), dq[2] * dq[2]
            pdd = [ddq[0] - l * (ddq[2] * sd + w_d2 * cd), ddq[1] + l * (ddq[2] * cd - w_d2 * sd)]
            ax, ay = pdd[0] + u[0], pdd[1] + u[1]
            v_dot = c * ax + s * ay + l * w * w
            w_dot = (-s * ax + c * ay - v * w) / l
            force = m * (v_dot + d * w * w)
            moment = inertia * w_dot - m * d * v * w
        tau_r = radius / 2 * (force + moment / half_axle)
        tau_l = radius / 2 * (force - moment / half_axle)
        if tau_max is not None:
            tau_r = max(-tau_max, min(tau_max, tau_r))
            tau_l = max(-tau_max, min(tau_max, tau_l))
        # §11: what was computed latency_samples ago (nothing before), then the rate limit.
        computed.append((tau_r, tau_l))
        tau_r, tau_l = computed[k - latency_samples] if k >= latency_samples else (0.0, 0.0)
        if torque_rate_limit_N_m_s is not None:
            step = torque_rate_limit_N_m_s * T0
            tau_r = min(max(tau_r, applied[0] - step), applied[0] + step)
            tau_l = min(max(tau_l, applied[1] - step), applied[1] + step)
        applied = (tau_r, tau_l)

        if k + 1 == samples:
            break
        h = T0 / n_sub
        for i in range(n_sub):
            ts = t + i * h

            def f(st, at):
                dr, dl = disturbance(at)
                return rates(st, tau_r + dr, tau_l + dl)
            k1 = f(state, ts)
            k2 = f([state[j] + h / 2 * k1[j] for j in range(5)], ts + h / 2)
            k3 = f([state[j] + h / 2 * k2[j] for j in range(5)], ts + h / 2)
            k4 = f([state[j] + h * k3[j] for j in range(5)], ts + h)
            state = [state[j] + h / 6 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]) for j in range(5)]
    return cost, False


def result_costs(result):
    """[(row, (independent cost, diverged), recorded cost)] for a result file's Table-1 optimum, its
    initial point and the paper's gains, on the result's own scenarios and settings."""
    settings = result["settings"]
    if settings["fractional"] not in ("gl", "gl_fft"):
        raise ValueError("only full-memory GL is modelled, not " + settings["fractional"])
    if result.get("robust") is not None:
        raise ValueError("a robust result is not modelled")
    controller = settings.get("controller", {"type": "paper", "lookahead_m": 0.2})
    weights = settings.get("channel_weights", {"x": 1.0, "y": 1.0, "theta": 1.0})
    loop = {"derivative_filter_s": settings.get("derivative_filter_s", 0.0),
            "latency_samples": settings.get("latency_samples", 0),
            "torque_rate_limit_N_m_s": settings.get("torque_rate_limit_N_m_s"),
            "channel_weights": (weights["x"], weights["y"], weights["theta"])}

    def total(g):
        gains = (g["Kp"], g["Ki"], g["Kd"], g["a"], g["b"])
        runs = [simulate(result["scenario_definitions"][sid], gains, settings["criterion"], settings["error_cap"],
                         controller["type"], controller["lookahead_m"], **loop) for sid in result["scenarios"]]
        return sum(cost for cost, _ in runs), any(diverged for _, diverged in runs)
    table1 = result["table1"]
    return [("optimum", total(table1["optimal"]), table1["optimal_cost"]),
            ("initial", total(table1["initial"]), table1["initial_cost"]),
            ("paper's gains", total(result["paper"]["gains"]), result["paper"]["cost"])]


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("result", help="a result file of fopid_tune tune")
    parser.add_argument("--tolerance", type=float, default=1e-3,
                        help="largest relative difference allowed for a row whose runs all converge")
    parser.add_argument("--diverged-tolerance", type=float, default=1e-2,
                        help="the same for a row where some run diverges: an unstable run amplifies rounding "
                             "exponentially, so two correct implementations part by far more than rounding")
    args = parser.parse_args()
    with open(args.result, encoding="utf-8") as f:
        result = json.load(f)
    failed = False
    for row, (model, diverged), recorded in result_costs(result):
        difference = abs(model - recorded) / abs(recorded)
        tolerance = args.diverged_tolerance if diverged else args.tolerance
        failed = failed or difference > tolerance
        print(f"{args.result}: {row}{' (diverges)' if diverged else ''}: independent model {model:.9g}, "
              f"fopid_tune {recorded:.9g}, relative difference {difference:.2e} (tolerance {tolerance:g})")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
