"""python3 -m rotorbeam.report paper DIR | sweep DIR: the report of a paper study or of a sweep
(rotorbeam.report.paper, rotorbeam.report.sweep). Exit status 0, 1 when the input is missing,
2 for a wrong command line."""
import sys

import matplotlib

matplotlib.use("Agg")  # files only: no window, whatever $DISPLAY says


def main(argv):
    if len(argv) != 3 or argv[1] not in ("paper", "sweep"):
        print(__doc__, file=sys.stderr)
        return 2
    if argv[1] == "paper":
        from . import paper

        return paper.write_report(argv[2])
    from . import sweep

    sweep.write_report(argv[2])
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
