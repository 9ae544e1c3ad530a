"""The reports of rotorbeam's studies, from the files the commands wrote: figures and report.md.

    python3 -m rotorbeam.report paper DIR    the paper study (`rotorbeam paper`): rotorbeam.report.paper
    python3 -m rotorbeam.report sweep DIR    a sweep (`rotorbeam sweep-report`): rotorbeam.report.sweep

From Python: rotorbeam.report.paper.write_report(DIR), rotorbeam.report.sweep.write_report(DIR).
NumPy and matplotlib only, not the compiled module: the CLI runs these without it.
"""
