"""The `rotorbeam` command of a pip-installed package (the wheel's console script): replaces
this process by the command-line tool inside the package, rotorbeam/_bin/rotorbeam, with the
same arguments (so its exit status and signals are the tool's own). It tells the tool where its
figure and report modules are (ROTORBEAM_PYTHON_DIR, this package's folder) and which
interpreter runs them (ROTORBEAM_PYTHON, this one: that of the environment pip installed into),
unless they are set already (apps/rotorbeam/support.hpp)."""

import os
import sys
from pathlib import Path


def main():
    package = Path(os.path.abspath(__file__)).parent  # not resolved: the build tree links its .py files
    tool = package / "_bin" / "rotorbeam"
    if not os.access(tool, os.X_OK):
        print(f"rotorbeam: the command-line tool is missing from the package ({tool}); reinstall it with "
              "`pip install .` from the source tree", file=sys.stderr)
        return 127
    environment = dict(os.environ)
    environment.setdefault("ROTORBEAM_PYTHON_DIR", str(package.parent))
    environment.setdefault("ROTORBEAM_PYTHON", sys.executable)
    sys.stdout.flush()
    os.execve(tool, ["rotorbeam", *sys.argv[1:]], environment)


if __name__ == "__main__":
    sys.exit(main())
