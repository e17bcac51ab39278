"""What the benchmark scripts share: running fopid_tune, spelling gains for --gains, and the
command a result file records, with the script's temporary folder written as $WORK so that the
committed results do not change from run to run."""
import os
import subprocess
import sys


def run(tool, args):
    """Runs fopid_tune with `args`; on failure the script stops with the command and its error."""
    done = subprocess.run([tool] + args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if done.returncode != 0:
        script = os.path.basename(sys.argv[0])
        sys.exit(f"{script}: {' '.join([tool] + args)} failed: {done.stderr.strip()}")


def gains_text(gains, names):
    """`Kp=…,Ki=…` in the order of `names`, every value as Python's shortest round-trip repr."""
    return ",".join(f"{n}={gains[n]!r}" for n in names)


def recorded_command(result, workdir):
    """The command a result file records, its paths under the temporary `workdir` as $WORK/…"""
    return result["command"].replace(os.path.join(workdir, ""), "$WORK/")
