"""Figures from the files the rotorbeam commands wrote (the CLI runs this; NumPy and matplotlib
only, not the compiled module):

    python3 -m rotorbeam.plot run RUN_DIR OUT_DIR   RUN_DIR/{timeseries,beam}.csv, summary.json
                                                    -> OUT_DIR/overview.png, beam.png (`rotorbeam plot`)
    python3 -m rotorbeam.plot campbell DIR          DIR/campbell.{csv,json} -> DIR/campbell.png
    python3 -m rotorbeam.plot stability DIR         DIR/linearization.json -> DIR/stability.png
    python3 -m rotorbeam.plot hover DIR             DIR/hover.json -> DIR/hover.png
    python3 -m rotorbeam.plot compare DIR           DIR/<mode>/ of compare-controllers -> DIR/comparison.png
"""
import sys

import matplotlib

matplotlib.use("Agg")  # files only: no window, whatever $DISPLAY says


def main(argv):
    from . import analysis, read_run, save_run_figures

    command, arguments = (argv[1], argv[2:]) if len(argv) > 1 else ("", [])
    if command == "run" and len(arguments) == 2:
        for path in save_run_figures(read_run(arguments[0]), arguments[1]):
            print(path)
        return 0
    if command == "compare" and len(arguments) == 1:
        from .compare import compare

        print(compare(arguments[0]))
        return 0
    if command in ("campbell", "stability", "hover") and len(arguments) == 1:
        getattr(analysis, command)(arguments[0])
        return 0
    print(__doc__, file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv))
