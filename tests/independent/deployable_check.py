#!/usr/bin/env python3
"""The deployability verdict of a result re-checked by a second implementation (issue 20, item 4):
the closed loop of docs/model.md §1–§5 and §9 with the torque limit applied (written from that page, with
fopid_model.py's references, GL weights and angle wrap; Python's standard library only) and the discrete
loop of §10 (L(z) = C(z) G(z) on the unit circle), not the tool's C++.

    deployable_check.py RESULT.json [--fopid-tune FOPID_TUNE] [--require-deployable]

For the result's optimum (table1.optimal, its scenarios as run with their torque limit, its law):
every scenario's run with the limit diverges nowhere and saturates briefly (at most the verdict's
saturated_fraction of its samples), the line continued to 1000 s is held (the lateral error decays and
stays below 1 mm over the last 100 s), and the discrete phase margin and Ms of the linear loop meet the
verdict's thresholds. Each of these is also compared with the value the tool recorded in its verdict
(the saturated fraction and the steady errors to 1e-6, the margins to 0.05° and 1e-3), so that the
verdict says what an outsider measures. --require-deployable also asks that the tool's verdict is
"deployable". With --fopid-tune, a short `tune --deployable` run of its own is checked the same way
first (its verdict as it comes: only the agreement is asked of it). Exits 1 on any failure.
"""
import argparse
import cmath
import copy
import json
import math
import operator
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from fopid_model import gl_weights, reference_function, wrap  # noqa: E402  (beside this file)


def closed_loop(scenario, gains, controller, lookahead_m, error_cap):
    """One run: per sample t, the posture error e (x, y, θ wrapped), the law's torques before the limit
    (the demand), the reference heading; and whether (and at which sample) it diverged."""
    robot = scenario["robot"]
    m, inertia, half_axle = robot["mass_kg"], robot["inertia_kg_m2"], robot["half_axle_m"]
    r, d, limit = robot["wheel_radius_m"], robot["cg_offset_m"], robot.get("tau_max_N_m")
    T0, n_sub = scenario["sample_time_s"], scenario["substeps"]
    n = round(scenario["horizon_s"] / T0)
    reference = reference_function(scenario["reference"])
    dist = scenario["disturbance"]
    amplitude = (dist["amplitude_right_N_m"], dist["amplitude_left_N_m"]) if dist["type"] == "sinusoid" else (0, 0)
    omega_d = dist.get("frequency_rad_s", 0.0)
    phase_d = dist.get("phase_rad", 0.0)
    kp, ki, kd, a, b = gains
    # u_k = Σ_j c_j e_{k−j}, c_j = Kp δ_j0 + Ki T0^a w_j(−a) + Kd T0^−b w_j(b) (§2).
    wi, wd = gl_weights(-a, n), gl_weights(b, n)
    kernel = [ki * T0 ** a * wi[j] + kd * T0 ** (-b) * wd[j] for j in range(n)]
    kernel[0] += kp
    backwards = kernel[::-1]  # u_k = Σ_i backwards[n−1−k+i] e_i, i = 0 … k
    channels = 3 if controller == "paper" else 2
    history = [[] for _ in range(channels)]
    start = scenario["start"]
    x, y, th = start["x_m"], start["y_m"], start["theta_rad"]
    v, w = start.get("v_m_s", 0.0), start.get("omega_rad_s", 0.0)
    out = {"t": [], "e": [], "demand": [], "theta_d": [], "diverged_at": None}

    def rates(state, tau_r, tau_l):
        _, _, heading, speed, yaw = state
        return (speed * math.cos(heading), speed * math.sin(heading), yaw,
                (tau_r + tau_l) / (r * m) - d * yaw * yaw,
                (half_axle * (tau_r - tau_l) / r + m * d * speed * yaw) / inertia)

    for k in range(n):
        t = k * T0
        q, dq, ddq = reference(t)
        e = (q[0] - x, q[1] - y, wrap(q[2] - th) if math.isfinite(th) else math.nan)
        finite = all(math.isfinite(z) for z in (x, y, th, v, w))
        if not finite or e[0] * e[0] + e[1] * e[1] > error_cap * error_cap:
            out["diverged_at"] = k
            break
        c, s = math.cos(th), math.sin(th)
        if controller == "paper":
            fed = e
        else:
            cd, sd = math.cos(q[2]), math.sin(q[2])
            fed = (q[0] + lookahead_m * cd - (x + lookahead_m * c), q[1] + lookahead_m * sd - (y + lookahead_m * s))
        u = []
        for ch in range(channels):
            history[ch].append(fed[ch])
            u.append(sum(map(operator.mul, backwards[n - 1 - k:], history[ch])))
        if controller == "paper":  # §2 step 4
            acc = [ddq[i] + u[i] for i in range(3)]
            force = m * (c * acc[0] + s * acc[1]) + m * d * w * w
            moment = m * d * (s * acc[0] - c * acc[1]) + inertia * acc[2]
        else:  # §9 steps 1-4
            l, cd, sd, w_d2 = lookahead_m, math.cos(q[2]), math.sin(q[2]), dq[2] * dq[2]
            ax = ddq[0] - l * (ddq[2] * sd + w_d2 * cd) + u[0]
            ay = ddq[1] + l * (ddq[2] * cd - w_d2 * sd) + u[1]
            v_dot, w_dot = c * ax + s * ay + l * w * w, (-s * ax + c * ay - v * w) / l
            force, moment = m * (v_dot + d * w * w), inertia * w_dot - m * d * v * w
        demand = (r / 2 * (force + moment / half_axle), r / 2 * (force - moment / half_axle))
        out["t"].append(t)
        out["e"].append(e)
        out["demand"].append(demand)
        out["theta_d"].append(q[2])
        tau = demand if limit is None else tuple(max(-limit, min(limit, z)) for z in demand)
        if k + 1 == n:
            break
        h = T0 / n_sub  # §3: RK4, the disturbance at each stage's time
        state = (x, y, th, v, w)
        for i in range(n_sub):
            ts = t + i * h

            def f(st, at):
                sin = math.sin(omega_d * at + phase_d)
                return rates(st, tau[0] + amplitude[0] * sin, tau[1] + amplitude[1] * sin)
            k1 = f(state, ts)
            k2 = f(tuple(state[j] + h / 2 * k1[j] for j in range(5)), ts + h / 2)
            k3 = f(tuple(state[j] + h / 2 * k2[j] for j in range(5)), ts + h / 2)
            k4 = f(tuple(state[j] + h * k3[j] for j in range(5)), ts + h)
            state = tuple(state[j] + h / 6 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]) for j in range(5))
        x, y, th, v, w = state
    return out


def open_loop(gains, T0, omega):
    """L(e^{jωT0}) of docs/model.md §10: C(z) = Kp + Ki T0^a (1 − z⁻¹)^−a + Kd T0^−b (1 − z⁻¹)^b and the held
    double integrator G(z) = T0² (z + 1) / (2 (z − 1)²)."""
    kp, ki, kd, a, b = gains
    z = cmath.exp(1j * omega * T0)
    back = 1 - 1 / z  # in the right half-plane: the principal powers are the operators'
    c = kp + ki * T0 ** a * back ** (-a) + kd * T0 ** (-b) * back ** b
    return c * T0 * T0 * (z + 1) / (2 * (z - 1) ** 2)


def discrete_margins(gains, T0, per_decade=2000):
    """(phase margin in degrees at the highest gain crossover, Ms) on a log grid from 1e-5 rad/s to π/T0,
    the crossover refined by bisection and the peak of |1/(1 + L)| by golden-section search."""
    top = math.log10(math.pi / T0)
    count = int((top + 5) * per_decade)
    omega = [10 ** (-5 + (top + 5) * i / count) for i in range(count)]  # the last point, z = −1, left out
    L = [open_loop(gains, T0, w) for w in omega]
    phase = [cmath.phase(L[0])]  # followed continuously from the bottom of the band
    for i in range(1, count):
        phase.append(phase[-1] + cmath.phase(L[i] / L[i - 1]))
    falls = [i for i in range(count - 1) if abs(L[i]) >= 1 > abs(L[i + 1])]
    sensitivity = [abs(1 / (1 + x)) for x in L]
    peak = max(range(count), key=sensitivity.__getitem__)
    lo, hi = omega[max(peak - 1, 0)], omega[min(peak + 1, count - 1)]
    golden = (math.sqrt(5) - 1) / 2
    for _ in range(100):
        m1, m2 = hi - golden * (hi - lo), lo + golden * (hi - lo)
        if abs(1 / (1 + open_loop(gains, T0, m1))) >= abs(1 / (1 + open_loop(gains, T0, m2))):
            hi = m2
        else:
            lo = m1
    ms = max(sensitivity[peak], abs(1 / (1 + open_loop(gains, T0, (lo + hi) / 2))))
    if not falls:
        return None, ms
    lo, hi = omega[falls[-1]], omega[falls[-1] + 1]
    for _ in range(80):  # bisection in ln ω
        mid = math.sqrt(lo * hi)
        lo, hi = (mid, hi) if abs(open_loop(gains, T0, mid)) >= 1 else (lo, mid)
    crossing = math.sqrt(lo * hi)
    at = phase[falls[-1]] + cmath.phase(open_loop(gains, T0, crossing) / L[falls[-1]])
    pm = (math.degrees(at) + 180.0 + 180.0) % 360.0 - 180.0  # 180° + ∠L, to [−180, 180)
    return pm, ms


def verdict_checks(result):
    return {c["name"]: c for c in result["deployability"]["checks"]}


def check_result(result, require_deployable, label):
    """[(what, ok, text)] for the result's optimum."""
    findings = []
    verdict = result["deployability"]
    checks = verdict_checks(result)
    thresholds = verdict["thresholds"]
    settings = result["settings"]
    if settings["fractional"] not in ("gl", "gl_fft"):
        raise ValueError("only full-memory GL is modelled, not " + settings["fractional"])
    for element in ("derivative_filter_s", "latency_samples", "torque_rate_limit_N_m_s"):
        if element in settings:
            raise ValueError(element + " is not modelled here")
    law = settings.get("controller", {"type": "paper", "lookahead_m": 0.2})
    g = result["table1"]["optimal"]
    gains = (g["Kp"], g["Ki"], g["Kd"], g["a"], g["b"])
    limit = verdict["torque_limit_N_m"]

    def add(what, ok, text):
        findings.append((label + ": " + what, ok, text))

    if require_deployable:
        add("the tool's verdict", verdict["verdict"] == "deployable" and all(c["ok"] for c in checks.values()),
            verdict["verdict"] + ", " + str(sum(not c["ok"] for c in checks.values())) + " checks fail")
    most_saturated = 0.0
    for sid in result["scenarios"]:
        scenario = copy.deepcopy(result["scenario_definitions"][sid])
        scenario["robot"]["tau_max_N_m"] = limit  # the robot as deployed, as the verdict judges it
        run = closed_loop(scenario, gains, law["type"], law["lookahead_m"], settings["error_cap"])
        n = round(scenario["horizon_s"] / scenario["sample_time_s"])
        add(sid + " with the limit diverges nowhere", run["diverged_at"] is None,
            "diverged at sample " + str(run["diverged_at"]) if run["diverged_at"] is not None else "converges")
        saturated = sum(1 for right, left in run["demand"] if max(abs(right), abs(left)) > limit) / n
        most_saturated = max(most_saturated, saturated)
        add(sid + " saturates briefly", saturated <= thresholds["saturated_fraction"],
            f"{100 * saturated:.3g} % of its samples ask a wheel for more than {limit} N m")
        settle = min(thresholds["settle_time_s"], scenario["horizon_s"] / 2)
        settled = [math.hypot(e[0], e[1]) for t, e in zip(run["t"], run["e"]) if t >= settle]
        steady = max(settled) if settled else float("nan")
        recorded = checks["steady error: " + sid]["value"]
        add(sid + " steady error as the tool records it",
            recorded is not None and abs(steady - recorded) <= 1e-6 * max(steady, 1e-3),
            f"independent {steady:.9g} m, fopid_tune {recorded}")
    recorded = checks["saturated samples"]["value"]
    add("the saturated fraction as the tool records it", abs(most_saturated - recorded) <= 1e-6,
        f"independent {most_saturated:.6g}, fopid_tune {recorded:.6g}")

    if "line" in result["scenarios"]:
        line = copy.deepcopy(result["scenario_definitions"]["line"])
        line["robot"]["tau_max_N_m"] = limit
        line["horizon_s"] = 1000.0
        line["reference"]["segments"][-1]["duration_s"] = 1000.0
        run = closed_loop(line, gains, law["type"], law["lookahead_m"], settings["error_cap"])
        lateral = [(t, abs(-math.sin(h) * e[0] + math.cos(h) * e[1]))
                   for t, e, h in zip(run["t"], run["e"], run["theta_d"])]
        held = run["diverged_at"] is None and len(lateral) == 10000
        early = max(z for t, z in lateral if 100 <= t < 200) if held else float("nan")
        late = max(z for t, z in lateral if t >= 900) if held else float("nan")
        add("a 1000 s line is held", held and late < 1e-3 and late <= early,
            f"largest lateral error {early:.3g} m over 100-200 s, {late:.3g} m over 900-1000 s")

    T0 = result["scenario_definitions"][result["scenarios"][0]]["sample_time_s"]
    pm, ms = discrete_margins(gains, T0)
    add("discrete phase margin", pm is not None and pm >= thresholds["phase_margin_deg"],
        f"{pm:.4g} deg (at least {thresholds['phase_margin_deg']})" if pm is not None else "no crossover")
    add("discrete Ms", ms <= thresholds["sensitivity"], f"{ms:.5g} (at most {thresholds['sensitivity']})")
    tool_pm, tool_ms = checks["discrete phase margin"]["value"], checks["discrete Ms"]["value"]
    add("the margins as the tool records them",
        pm is not None and tool_pm is not None and abs(pm - tool_pm) <= 0.05 and abs(ms - tool_ms) <= 1e-3 * tool_ms,
        f"independent PM {pm}, Ms {ms}; fopid_tune PM {tool_pm}, Ms {tool_ms}")
    return findings


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("result", help="a result file of fopid_tune tune (e.g. results/deployable.json)")
    parser.add_argument("--fopid-tune", help="also check a short tune --deployable run of this program")
    parser.add_argument("--require-deployable", action="store_true", help="the result's verdict must be deployable")
    args = parser.parse_args()
    findings = []
    if args.fopid_tune:
        with tempfile.TemporaryDirectory() as folder:
            out = os.path.join(folder, "short.json")
            subprocess.run([args.fopid_tune, "--deployable", "--scenario", "circle,line_disturbed", "--budget", "60",
                            "--samples", "4", "--validate", "20", "--threads", "2", "--quiet",
                            "--verdict-thresholds", "probe_horizon_s=200", "--out", out],
                           check=True, stdout=subprocess.DEVNULL)
            with open(out, encoding="utf-8") as f:
                findings += check_result(json.load(f), False, "short --deployable run")
    with open(args.result, encoding="utf-8") as f:
        findings += check_result(json.load(f), args.require_deployable, args.result)
    failed = False
    for what, ok, text in findings:
        failed = failed or not ok
        print(f"{'ok    ' if ok else 'FAILED'} {what}: {text}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
