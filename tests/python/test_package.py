"""The package: its version is the program's, it imports from any folder, and `cmake --install`
puts it where Debian's python3 finds it."""
import os
import subprocess
import sys

import fopid


def test_version_is_the_programs(run_cli):
    assert run_cli(["--version"]).stdout == f"fopid_tune {fopid.__version__}\n"


def test_imports_from_any_folder(tmp_path):
    # PYTHONPATH=<build>/python, the package folder's parent, as docs/python.md says.
    package_parent = os.path.dirname(os.path.dirname(os.path.abspath(fopid.__file__)))
    env = dict(os.environ, PYTHONPATH=package_parent)
    done = subprocess.run([sys.executable, "-c", "import fopid; print(fopid.__file__)"], cwd=tmp_path,
                          capture_output=True, text=True, env=env)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip().endswith(os.path.join("python", "fopid", "__init__.py"))


def cache_value(build, name):
    with open(os.path.join(build, "CMakeCache.txt")) as cache:
        for line in cache:
            if line.startswith(name + ":"):
                return line.split("=", 1)[1].strip()
    raise AssertionError(f"{name} not in {build}/CMakeCache.txt")


def test_cmake_install_puts_it_on_pythons_path(fopid_tune, tmp_path):
    build = os.path.dirname(fopid_tune)
    stage = tmp_path / "stage"
    done = subprocess.run(["cmake", "--install", build, "--prefix", str(stage), "--component", "python"],
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    folder = cache_value(build, "FOPID_PYTHON_INSTALL_DIR")  # relative to the prefix
    assert (stage / folder / "fopid" / "__init__.py").is_file()
    # The folder under the configured prefix (/usr/local: lib/python3.X/dist-packages; /usr:
    # lib/python3/dist-packages) is on the path of the python the module was built for.
    prefix = cache_value(build, "CMAKE_INSTALL_PREFIX")
    path = subprocess.run([sys.executable, "-c", "import sys; print(chr(10).join(sys.path))"], capture_output=True,
                          text=True, env={k: v for k, v in os.environ.items() if k != "PYTHONPATH"}).stdout.split()
    assert os.path.join(prefix, folder) in path
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONPATH"] = str(stage / folder)
    code = "import fopid, numpy as np; print(fopid.__file__, fopid.Problem(scenario='line').evaluate(np.array([[1.0, 1, 1, 0.7, 0.1]]))[0] > 0)"
    ran = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True, env=env)
    assert ran.returncode == 0, ran.stderr
    assert ran.stdout.split() == [str(stage / folder / "fopid" / "__init__.py"), "True"]
