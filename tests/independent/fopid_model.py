#!/usr/bin/env python3
"""The closed loop of docs/model.md, written from that page alone (not from the C++ code), to check
the tool's costs against a second implementation: §1 (robot, reduced dynamics, clip, disturbance),
§2 (the paper's computed-torque law and the four fractional operators: full-memory, short-memory
and blocked Grünwald–Letnikov, and Oustaloup's filter), §3 (classic RK4, n_sub steps a sample),
§4 (circle, lemniscate and segment references), §5 (IAE, ISE, ITAE, ITSE with the error cap and the
divergence rule, and the channel weights), §7 (a drawn plant: mismatched mass, inertia, centre of
mass and wheel radii, a torque limit, no sensor noise), §8 (the control effort), §9 (the
offset-point law) and §11 (the derivative filter, the latency, the torque-rate limit). Standard
library only, so that any python3 runs it.

    fopid_model.py RESULT.json [--tolerance 1e-3]

re-computes the costs of the result's Table-1 optimum, its initial point and the paper's gains on
the scenarios the result records (their definitions as run: robot, limit, start, horizon,
reference, disturbance) with its criterion, error cap, channel weights, fractional operator,
controller and loop elements, prints
each beside the cost the tool recorded with their relative difference, and exits 1 if one exceeds
its tolerance (--tolerance for a row whose runs converge, --diverged-tolerance for one where a run
diverges). A robust result is modelled when its uncertainty set draws one plant only (every
parameter "fixed", no pose noise): the tool's random draws come from its own generator, which
docs/model.md does not define.
"""
import argparse
import json
import math
import operator
import sys
from collections import namedtuple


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


# The fractional operator of §2 and its settings, as a result file's `settings` names them.
DEFAULT_FRACTIONAL = {"fractional": "gl", "memory_length": 200, "block_length": 10, "oustaloup_order": 4,
                      "band_low_rad_s": 0.001, "band_high_rad_s": 10.0}


def fused_kernel(gains, T0, samples):
    """c_j = Kp δ_j0 + Ki T0^a w_j(−a) + Kd T0^(−b) w_j(b), j = 0 … samples − 1 (§2)."""
    kp, ki, kd, a, b = gains
    wi, wd = gl_weights(-a, samples), gl_weights(b, samples)
    kernel = [ki * T0 ** a * wi[j] + kd * T0 ** (-b) * wd[j] for j in range(samples)]
    kernel[0] += kp
    return kernel


def split_kernels(gains, T0, samples):
    """The fused kernel taken apart for the derivative filter (§11): (Kp δ_j0 + Ki T0^a w_j(−a),
    Kd T0^(−b) w_j(b)), j = 0 … samples − 1."""
    kp, ki, kd, a, b = gains
    wi, wd = gl_weights(-a, samples), gl_weights(b, samples)
    proportional_integral = [ki * T0 ** a * wi[j] for j in range(samples)]
    proportional_integral[0] += kp
    return proportional_integral, [kd * T0 ** (-b) * wd[j] for j in range(samples)]


def blocked_kernel(kernel, memory, block):
    """gl_blocked (§2): lags below `memory` exact, the older ones in blocks of `block` lags (the
    last one shorter where the run ends), each lag of a block given the block's mean kernel."""
    out = list(kernel[:memory])
    for start in range(memory, len(kernel), block):
        part = kernel[start:start + block]
        out.extend([sum(part) / len(part)] * len(part))
    return out


class ConvolutionChannel:
    """u_k = Σ_{j=0..min(k, window−1)} c_j e_{k−j}: gl, gl_fft (the same sum), gl_short (window
    M) and gl_blocked (the blocked kernel, window N)."""

    def __init__(self, kernel, window):
        self.reversed_kernel = kernel[::-1]
        self.window = window
        self.history = []

    def step(self, e):
        self.history.append(e)
        k, n = len(self.history) - 1, len(self.reversed_kernel)
        lags = min(k + 1, self.window)
        return sum(map(operator.mul, self.reversed_kernel[n - lags:], self.history[k + 1 - lags:]))


def oustaloup_sections(alpha, order, low, high, T0):
    """The 2N + 1 Tustin sections (b0, b1, a1) of s^α over [low, high] (§2), and the gain ωh^α."""
    c, n = 2.0 / T0, order
    sections = []
    for i in range(-n, n + 1):
        zero = low * (high / low) ** ((i + n + (1 - alpha) / 2) / (2 * n + 1))
        pole = low * (high / low) ** ((i + n + (1 + alpha) / 2) / (2 * n + 1))
        sections.append(((c + zero) / (c + pole), (zero - c) / (c + pole), (pole - c) / (c + pole)))
    return sections, high ** alpha


class OustaloupChannel:
    """u_k = Kp e_k + Ki I^a[e]_k + Kd D^b[e]_k with each operator Oustaloup's filter (§2); with
    `part` "proportional_integral" or "derivative" only those terms (the two parts of §11's filter)."""

    def __init__(self, gains, settings, T0, part="all"):
        kp, ki, kd, a, b = gains
        self.kp, self.ki, self.kd = kp, ki, kd
        if part == "proportional_integral":
            self.kd = 0.0
        elif part == "derivative":
            self.kp = self.ki = 0.0
        args = (settings["oustaloup_order"], settings["band_low_rad_s"], settings["band_high_rad_s"], T0)
        self.filters = [oustaloup_sections(-a, *args), oustaloup_sections(b, *args)]
        self.states = [[(0.0, 0.0)] * len(f[0]) for f in self.filters]  # (x_{k−1}, y_{k−1}) a section

    def filtered(self, which, e):
        sections, gain = self.filters[which]
        state, x = self.states[which], e
        for i, (b0, b1, a1) in enumerate(sections):
            x_previous, y_previous = state[i]
            y = b0 * x + b1 * x_previous - a1 * y_previous
            state[i] = (x, y)
            x = y
        return gain * x

    def step(self, e):
        return self.kp * e + self.ki * self.filtered(0, e) + self.kd * self.filtered(1, e)


class FilteredDerivativeChannel:
    """§11: u_k = (Kp e_k + Ki I^a[e]_k) + D_k, D_k = p D_{k−1} + (1 − p) d_k, d_k = Kd D^b[e]_k,
    from two channels giving the two parts."""

    def __init__(self, proportional_integral, derivative, filter_s, T0):
        self.parts = proportional_integral, derivative
        self.pole, self.gain = filter_s / (filter_s + T0), T0 / (filter_s + T0)
        self.smoothed = 0.0

    def step(self, e):
        self.smoothed = self.pole * self.smoothed + self.gain * self.parts[1].step(e)
        return self.parts[0].step(e) + self.smoothed


def convolution_channel(kernel, settings, samples):
    """The GL operator of settings["fractional"] on one (fused or partial) kernel."""
    method = settings["fractional"]
    if method in ("gl", "gl_fft"):
        return ConvolutionChannel(kernel, samples)
    if method == "gl_short":
        return ConvolutionChannel(kernel, settings["memory_length"])
    if method == "gl_blocked":
        return ConvolutionChannel(blocked_kernel(kernel, settings["memory_length"], settings["block_length"]), samples)
    raise ValueError("unknown fractional operator " + method)


def make_channel(gains, settings, T0, samples, derivative_filter_s=0.0):
    oustaloup = settings["fractional"] == "oustaloup"
    if derivative_filter_s <= 0:  # no filter: the fused kernel of §2
        if oustaloup:
            return OustaloupChannel(gains, settings, T0)
        return convolution_channel(fused_kernel(gains, T0, samples), settings, samples)
    if oustaloup:
        parts = [OustaloupChannel(gains, settings, T0, part) for part in ("proportional_integral", "derivative")]
    else:
        parts = [convolution_channel(kernel, settings, samples) for kernel in split_kernels(gains, T0, samples)]
    return FilteredDerivativeChannel(*parts, derivative_filter_s, T0)


# One closed-loop run (§5): the cost, whether it diverged and at which sample (−1: never), and the
# control effort of §8.
Run = namedtuple("Run", "cost diverged diverged_at_sample effort")


_runs_done = {}  # a run is a function of its arguments alone: each is computed once a process


# The loop elements of §11 and the channel weights of §5, as run() takes them: all off.
DEFAULT_LOOP = {"derivative_filter_s": 0.0, "latency_samples": 0, "torque_rate_limit_N_m_s": None,
                "channel_weights": (1.0, 1.0, 1.0)}


def run(scenario, gains, criterion="iae", error_cap=10.0, controller="paper", lookahead_m=0.2, *, fractional=None,
        plant=None, loop=None):
    """The run of one scenario (a dict in the scenario file format) for gains (Kp, Ki, Kd, a, b).
    `fractional`: the operator's settings (DEFAULT_FRACTIONAL's keys; missing ones take its values).
    `plant`: the drawn robot of §7 the controller drives (drawn_plant()), or None for the nominal one.
    `loop`: the loop elements and channel weights (DEFAULT_LOOP's keys; missing ones take its values)."""
    key = json.dumps([scenario, list(gains), criterion, error_cap, controller, lookahead_m, fractional, plant, loop],
                     sort_keys=True)
    if key not in _runs_done:
        _runs_done[key] = _run(scenario, gains, criterion, error_cap, controller, lookahead_m, fractional, plant,
                               dict(DEFAULT_LOOP, **(loop or {})))
    return _runs_done[key]


def _run(scenario, gains, criterion, error_cap, controller, lookahead_m, fractional, plant, loop):
    settings = dict(DEFAULT_FRACTIONAL, **(fractional or {}))
    channel_weights, latency, rate_limit = loop["channel_weights"], loop["latency_samples"], loop["torque_rate_limit_N_m_s"]
    robot = scenario["robot"]
    m, inertia, half_axle = robot["mass_kg"], robot["inertia_kg_m2"], robot["half_axle_m"]
    radius, d, tau_max = robot["wheel_radius_m"], robot["cg_offset_m"], robot.get("tau_max_N_m")
    if plant is None:
        plant = {"mass_kg": m, "inertia_kg_m2": inertia, "cg_offset_m": d, "wheel_radius_right_m": radius,
                 "wheel_radius_left_m": radius, "tau_max_N_m": tau_max}
    pm, pi, pd = plant["mass_kg"], plant["inertia_kg_m2"], plant["cg_offset_m"]
    pr, pl, tau_max = plant["wheel_radius_right_m"], plant["wheel_radius_left_m"], plant["tau_max_N_m"]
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

    channels = [make_channel(gains, settings, T0, samples, loop["derivative_filter_s"])
                for _ in range(3 if controller == "paper" else 2)]
    computed, applied = [], (0.0, 0.0)  # §11: torques in flight, the last applied
    start = scenario["start"]
    state = [start["x_m"], start["y_m"], start["theta_rad"], start.get("v_m_s", 0.0), start.get("omega_rad_s", 0.0)]
    weight = {"iae": lambda t, e: abs(e), "ise": lambda t, e: e * e,
              "itae": lambda t, e: t * abs(e), "itse": lambda t, e: t * e * e}[criterion]
    cost, effort = 0.0, 0.0

    def rates(s, tau_r, tau_l):
        """§7's plant (§1's when every parameter is nominal), wheel torques after clip and disturbance."""
        _, _, th, v, w = s
        # A diverging run may overflow inside a sample; the next sample's test then stops it.
        c, s = (math.cos(th), math.sin(th)) if math.isfinite(th) else (math.nan, math.nan)
        right, left = tau_r / pr, tau_l / pl
        return [v * c, v * s, w, (right + left) / pm - pd * w * w, (half_axle * (right - left) + pm * pd * v * w) / pi]

    for k in range(samples):
        t = k * T0
        q, dq, ddq = reference(t)
        x, y, th, v, w = state
        e = [q[0] - x, q[1] - y, wrap(q[2] - th) if math.isfinite(th) else math.nan]
        if not all(math.isfinite(z) for z in state) or e[0] * e[0] + e[1] * e[1] > error_cap * error_cap:
            cost += T0 * sum(sum(channel_weights) * weight(j * T0, error_cap) for j in range(k, samples))
            return Run(cost, True, k, effort)
        cost += T0 * sum(cw * weight(t, min(abs(ec), error_cap)) for cw, ec in zip(channel_weights, e))

        c, s = math.cos(th), math.sin(th)
        if controller == "paper":
            fed = e
        else:
            l = lookahead_m
            cd, sd = math.cos(q[2]), math.sin(q[2])
            fed = [q[0] + l * cd - (x + l * c), q[1] + l * sd - (y + l * s)]
        u = [channel.step(value) for channel, value in zip(channels, fed)]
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
        # §11: what was computed latency samples ago (nothing before), then the rate limit.
        computed.append((tau_r, tau_l))
        tau_r, tau_l = computed[k - latency] if k >= latency else (0.0, 0.0)
        if rate_limit is not None:
            step = rate_limit * T0
            tau_r = min(max(tau_r, applied[0] - step), applied[0] + step)
            tau_l = min(max(tau_l, applied[1] - step), applied[1] + step)
        applied = (tau_r, tau_l)
        effort += T0 * (tau_r * tau_r + tau_l * tau_l)  # §8: of the applied torques

        if k + 1 == samples:
            break
        h = T0 / n_sub
        for i in range(n_sub):
            ts = t + i * h
            # The disturbance at each stage's own time (§3).
            d0, d1, d2 = disturbance(ts), disturbance(ts + h / 2), disturbance(ts + h)
            k1 = rates(state, tau_r + d0[0], tau_l + d0[1])
            k2 = rates([z + h / 2 * dz for z, dz in zip(state, k1)], tau_r + d1[0], tau_l + d1[1])
            k3 = rates([z + h / 2 * dz for z, dz in zip(state, k2)], tau_r + d1[0], tau_l + d1[1])
            k4 = rates([z + h * dz for z, dz in zip(state, k3)], tau_r + d2[0], tau_l + d2[1])
            state = [z + h / 6 * (a + 2 * b + 2 * c + d) for z, a, b, c, d in zip(state, k1, k2, k3, k4)]
    return Run(cost, False, -1, effort)


def simulate(scenario, gains, criterion="iae", error_cap=10.0, controller="paper", lookahead_m=0.2, *, fractional=None,
             plant=None, loop=None):
    """(cost, diverged) of run()."""
    r = run(scenario, gains, criterion, error_cap, controller, lookahead_m, fractional=fractional, plant=plant,
            loop=loop)
    return r.cost, r.diverged


# An uncertainty file's parameters (the tool's format, include/fopid/model/uncertainty.hpp): the
# key with the unit gives the value, the "_scale" key a factor of the scenario's nominal robot.
UNCERTAIN_PARAMETERS = [("mass_kg", "mass_scale", "mass_kg", "mass_kg"),
                        ("inertia_kg_m2", "inertia_scale", "inertia_kg_m2", "inertia_kg_m2"),
                        ("cg_offset_m", "cg_offset_scale", "cg_offset_m", "cg_offset_m"),
                        ("wheel_radius_right_m", "wheel_radius_right_scale", "wheel_radius_m", "wheel_radius_right_m"),
                        ("wheel_radius_left_m", "wheel_radius_left_scale", "wheel_radius_m", "wheel_radius_left_m")]


def drawn_plant(uncertainty, scenario):
    """The one plant (§7) that an uncertainty set of fixed values draws for `scenario`: a dict for
    run(). Raises ValueError for a set with random parameters, pose noise or an extra disturbance."""
    block = dict(uncertainty.get("default", {}))
    block.update(uncertainty.get("scenarios", {}).get(scenario["id"], {}))
    robot = scenario["robot"]

    def fixed(spec, what):
        if spec.get("type") != "fixed":
            raise ValueError(f"{what}: a {spec.get('type')} distribution is drawn by the tool's generator, "
                             "not modelled (only \"fixed\")")
        return spec["value"]
    plant = {"tau_max_N_m": robot.get("tau_max_N_m")}
    for value_key, scale_key, nominal_key, plant_key in UNCERTAIN_PARAMETERS:
        if value_key in block:
            plant[plant_key] = fixed(block[value_key], value_key)
        elif scale_key in block:
            plant[plant_key] = fixed(block[scale_key], scale_key) * robot[nominal_key]
        else:
            plant[plant_key] = robot[nominal_key]
    if "tau_max_N_m" in block:
        plant["tau_max_N_m"] = fixed(block["tau_max_N_m"], "tau_max_N_m")
    noise = block.get("pose_noise", {})
    if any(noise.get(k, 0.0) != 0.0 for k in ("x_m", "y_m", "theta_rad")):
        raise ValueError("pose noise is drawn by the tool's generator, not modelled")
    if block.get("extra_disturbance", {"type": "none"})["type"] != "none":
        raise ValueError("an extra disturbance is not modelled")
    return plant


def result_settings(result):
    """A result file's run() keywords but the plant, and the drawn plant of each scenario (None if nominal)."""
    settings = result["settings"]
    controller = settings.get("controller", {"type": "paper", "lookahead_m": 0.2})
    keywords = {"criterion": settings["criterion"], "error_cap": settings["error_cap"],
                "controller": controller["type"], "lookahead_m": controller["lookahead_m"],
                "fractional": {key: settings[key] for key in DEFAULT_FRACTIONAL if key in settings}}
    weights = settings.get("channel_weights", {"x": 1.0, "y": 1.0, "theta": 1.0})
    keywords["loop"] = {"derivative_filter_s": settings.get("derivative_filter_s", 0.0),
                        "latency_samples": settings.get("latency_samples", 0),
                        "torque_rate_limit_N_m_s": settings.get("torque_rate_limit_N_m_s"),
                        "channel_weights": (weights["x"], weights["y"], weights["theta"])}
    robust = result.get("robust")
    definitions = result["scenario_definitions"]
    plants = {sid: (drawn_plant(robust["uncertainty"], definitions[sid]) if robust else None)
              for sid in result["scenarios"]}
    return keywords, plants


def as_tuple(g):
    return g["Kp"], g["Ki"], g["Kd"], g["a"], g["b"]


def result_costs(result):
    """[(row, (independent cost, diverged), recorded cost)] for a result file's Table-1 optimum, its
    initial point and the paper's gains, on the result's own scenarios and settings."""
    keywords, plants = result_settings(result)
    definitions = result["scenario_definitions"]

    def total(g):
        runs = [simulate(definitions[sid], as_tuple(g), plant=plants[sid], **keywords) for sid in result["scenarios"]]
        # Every draw of a set of fixed values is the same plant, so every risk measure of the
        # draws' costs is that plant's cost.
        return sum(cost for cost, _ in runs), any(diverged for _, diverged in runs)
    table1 = result["table1"]
    return [("optimum", total(table1["optimal"]), table1["optimal_cost"]),
            ("initial", total(table1["initial"]), table1["initial_cost"]),
            ("paper's gains", total(result["paper"]["gains"]), result["paper"]["cost"])]


def result_scenario_runs(result):
    """[(row, scenario id, independent Run, the metrics the result records)] for the best gains of
    each run and the paper's gains of a nominal result, scenario by scenario."""
    if result.get("robust") is not None:
        raise ValueError("a robust result records no nominal per-scenario metrics")
    keywords, _ = result_settings(result)
    definitions = result["scenario_definitions"]
    rows = [(f"{run['optimizer']} optimum", run["best_gains"], run["scenarios"]) for run in result["runs"]]
    rows.append(("paper's gains", result["paper"]["gains"], result["paper"]["scenarios"]))
    return [(row, sid, run(definitions[sid], as_tuple(gains), **keywords), metrics[sid])
            for row, gains, metrics in rows for sid in result["scenarios"]]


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
