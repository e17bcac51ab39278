#!/usr/bin/env python3
"""Figures of the Padula–Visioli benchmark (issue 24, item 4): rule vs ours, drawn from fopid_tune's own traces.

    padula_visioli_figures.py FOPID_TUNE PADULA_VISIOLI.json OUT_DIR [--gnuplot G]

For a few representative cells (set point and load, Ms 1.4, τ = 0.3 and 0.7) it runs
`fopid_tune plot --plant ... --gains ...` for the rule's controller, the nominal optimum (`tuned`)
and, where the file has it, the robust optimum, each on the cell's own task and grid, and overlays
what those runs wrote (data/<task>.csv: t,r,y,e,u,d; data/loop_continuous.csv: the exact L(jω))
in two PNGs per cell:

  <task>_ms<M>_tau<τ>_response.png   y (and r, or the load d) above, the plant input u below
  <task>_ms<M>_tau<τ>_bode.png       |L(jω)| in dB and ∠L(jω) in degrees, exact, with its dead time

Nothing is computed here: every curve is a column of a file fopid_tune wrote; the legends carry
each controller's IAE and Ms from PADULA_VISIOLI.json (simulate's and analyze's).
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from fopid_cli import gains_text, run  # noqa: E402
from padula_visioli import SERIES, grid, plant_name  # noqa: E402

CELLS = [("setpoint", 1.4, 0.3), ("setpoint", 1.4, 0.7), ("load", 1.4, 0.3), ("load", 1.4, 0.7)]
COLOURS = {"rule": "#000000", "tuned": "#0072B2", "robust": "#D55E00"}
LABELS = {"rule": "rule", "tuned": "ours (nominal)", "robust": "ours (robust, ±20 % K,T,L)"}
WIDTH, HEIGHT = 800, 600


def controllers(cell):
    """(key, gains, iae, ms) of each controller drawn for the cell."""
    out = [("rule", cell["rule"]), ("tuned", cell["tuned"])]
    if "robust" in cell:
        out.append(("robust", cell["robust"]["robust"]))
    return [(k, row["gains"], row["iae"], row["ms"]) for k, row in out]


def quoted(path):
    return "'" + path.replace("'", "''") + "'"


def response_script(cell, runs, name, task):
    load = task == "load"
    title = (f"{'Load step at the plant input' if load else 'Set-point step'}: "
             f"e^(-{cell['plant']['L']:.4g} s)/(s + 1), tau {cell['tau']}, Ms target {cell['ms_target']}")
    s = ["reset", f"set terminal pngcairo size {WIDTH},{HEIGHT} font ',9'", f"set output {quoted(name + '_response.png')}",
         "set encoding utf8", "set datafile separator ','", "set termoption noenhanced", "set grid lc rgb '#d0d0d0'",
         f"set multiplot layout 2,1 title {quoted(title)}", f"set xrange [0:{cell['horizon_s']!r}]",
         f"set key {'top' if load else 'bottom'} right opaque", "set offsets 0, 0, graph 0.05, graph 0.05", "set ylabel 'output y'"]
    curves = [f"{quoted(d)} skip 1 using 1:3 with lines lw 2 lc rgb '{COLOURS[k]}' title {quoted(f'{LABELS[k]}: IAE {iae:.4f}, Ms {ms:.3f}')}"
              for k, d, iae, ms in runs]
    reference = runs[0][1]
    curves.append(f"{quoted(reference)} skip 1 using 1:{6 if load else 2} with lines lw 1 dt 2 lc rgb '#808080' "
                  f"title {quoted('load d' if load else 'reference r')}")
    s.append("plot " + ", ".join(curves))
    s += ["set xlabel 't (s)'", "set ylabel 'plant input u'", "set key off"]
    s.append("plot " + ", ".join(f"{quoted(d)} skip 1 using 1:5 with lines lw 2 lc rgb '{COLOURS[k]}'" for k, d, _, _ in runs))
    s += ["unset multiplot", "unset output"]
    return "\n".join(s) + "\n"


def bode_script(cell, runs, name):
    title = f"Bode, exact L(jw) with the dead time: {cell['task']}, tau {cell['tau']}, Ms target {cell['ms_target']}"
    s = ["reset", f"set terminal pngcairo size {WIDTH},{HEIGHT} font ',9'", f"set output {quoted(name + '_bode.png')}",
         "set encoding utf8", "set datafile separator ','", "set termoption noenhanced", "set grid lc rgb '#d0d0d0'",
         f"set multiplot layout 2,1 title {quoted(title)}", "set logscale x", "set format x '%g'", "set xrange [0.01:100]",
         "set key bottom left opaque", "set ylabel '|L| (dB)'"]
    s.append("plot " + ", ".join(
        f"{quoted(d)} skip 1 using 1:(20*log10($2)) with lines lw 2 lc rgb '{COLOURS[k]}' title {quoted(f'{LABELS[k]}, Ms {ms:.3f}')}"
        for k, d, _, ms in runs) + ", 0 with lines lc rgb '#808080' notitle")
    s += ["set xlabel 'w (rad/s)'", "set ylabel 'phase of L (deg)'", "set yrange [-720:*]", "set key off"]
    s.append("plot " + ", ".join(f"{quoted(d)} skip 1 using 1:3 with lines lw 2 lc rgb '{COLOURS[k]}'" for k, d, _, _ in runs)
             + ", -180 with lines lc rgb '#808080'")
    s += ["unset multiplot", "unset output"]
    return "\n".join(s) + "\n"


def main():
    p = argparse.ArgumentParser()
    p.add_argument("tool")
    p.add_argument("results")
    p.add_argument("out_dir")
    p.add_argument("--gnuplot", default="gnuplot")
    a = p.parse_args()
    with open(a.results) as f:
        cells = {(c["task"], c["ms_target"], c["tau"]): c for c in json.load(f)["cells"]}
    os.makedirs(a.out_dir, exist_ok=True)
    with tempfile.TemporaryDirectory() as work:
        for key in CELLS:
            cell = cells[key]
            name = f"{cell['task']}_ms{cell['ms_target']}_tau{cell['tau']}"
            traces, loops = [], []
            for k, gains, iae, ms in controllers(cell):
                folder = os.path.join(work, name, k)
                args = ["plot", "--plant", plant_name(cell["tau"]), "--controller", "fopid_series",
                        "--gains", gains_text(gains, SERIES), "--task", cell["task"]] + grid(cell["tau"])
                run(a.tool, args + ["--format", "png", "--gnuplot", a.gnuplot, "--out", folder])
                traces.append((k, os.path.join(folder, "data", cell["task"] + ".csv"), iae, ms))
                loops.append((k, os.path.join(folder, "data", "loop_continuous.csv"), iae, ms))
            script = os.path.join(work, name + ".gp")
            with open(script, "w") as f:
                f.write(response_script(cell, traces, os.path.join(work, name), cell["task"]))
                f.write(bode_script(cell, loops, os.path.join(work, name)))
            subprocess.run([a.gnuplot, script], check=True)
            for suffix in ("_response.png", "_bode.png"):  # whole files only into OUT_DIR
                shutil.copyfile(os.path.join(work, name + suffix), os.path.join(a.out_dir, name + suffix + ".part"))
                os.replace(os.path.join(a.out_dir, name + suffix + ".part"), os.path.join(a.out_dir, name + suffix))


if __name__ == "__main__":
    main()
