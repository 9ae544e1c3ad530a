"""Ctrl-C: SIGINT sent to this process stops a long run cleanly with status "interrupted",
and Python's KeyboardInterrupt is intact outside runs."""

import os
import signal
import threading
import time

import pytest

import rotorbeam


def interrupt_after(seconds):
    timer = threading.Timer(seconds, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    return timer


# A process that starts with SIGINT ignored (a background job of a shell without job control,
# nohup) keeps it so: rotorbeam leaves an ignored SIGINT alone (sigint_is_pythons), so these
# tests of Ctrl-C need Python's own handler in place.
needs_pythons_sigint = pytest.mark.skipif(
    signal.getsignal(signal.SIGINT) is not signal.default_int_handler,
    reason="SIGINT was ignored or taken over when this process started")


@pytest.fixture
def long_run(root):
    # FD N = 21 under SDRE for 100 s of simulated time: minutes of wall time.
    return rotorbeam.Config.from_toml(root / "examples" / "finite_difference.toml").set("time.end", 100.0)


def assert_keyboard_interrupt_intact():
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
    with pytest.raises(KeyboardInterrupt):
        os.kill(os.getpid(), signal.SIGINT)
        time.sleep(5)


@needs_pythons_sigint
def test_sigint_stops_a_long_run(long_run, tmp_path):
    start = time.monotonic()
    interrupt_after(1.0)
    result = rotorbeam.run(long_run, out=tmp_path / "run", progress=False)
    elapsed = time.monotonic() - start
    assert result.status == "interrupted"
    assert result.message.startswith("interrupted at t = ")
    assert 0 < result.t[-1] < 100.0 and elapsed < 30
    # The files say so too, as the CLI's.
    assert '"status": "interrupted"' in (tmp_path / "run" / "summary.json").read_text()
    assert_keyboard_interrupt_intact()


@needs_pythons_sigint
def test_sigint_stops_a_python_controller_loop(long_run):
    cfg = long_run.copy().set("control.mode", "open-loop")
    interrupt_after(1.0)
    result = rotorbeam.Simulation(cfg).run_until(100.0, controller=lambda t, x: (0.0, 0.1))
    assert result.status == "interrupted"
    interrupt_after(1.0)
    assert rotorbeam.run(cfg, progress=False, controller=lambda t, x: (0.0, 0.1)).status == "interrupted"
    assert_keyboard_interrupt_intact()


def test_a_users_handler_is_left_alone(long_run):
    calls = []
    previous = signal.signal(signal.SIGINT, lambda number, frame: calls.append(number))
    try:
        interrupt_after(0.5)
        # About 1 s of wall time: the signal arrives during the run.
        result = rotorbeam.run(long_run.copy().set("time.end", 0.7), progress=False)
        time.sleep(1.0)  # Python runs the handler once the run has returned
        assert result.ok  # not stopped: the user's handler decides
        assert calls == [signal.SIGINT]
    finally:
        signal.signal(signal.SIGINT, previous)


def test_an_ignored_sigint_stays_ignored(long_run):
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        interrupt_after(0.5)
        # About 1 s of wall time: the signal arrives during the run, which does not stop.
        result = rotorbeam.run(long_run.copy().set("time.end", 0.7), progress=False)
        assert result.ok
        assert signal.getsignal(signal.SIGINT) is signal.SIG_IGN
    finally:
        signal.signal(signal.SIGINT, previous)
