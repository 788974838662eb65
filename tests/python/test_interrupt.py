"""Ctrl-C during a long trace: with the GIL released the module's calling thread still runs
Python's signal handlers every 100 ms, asks the library to stop (its loops stop within a block)
and raises KeyboardInterrupt; so a SIGINT one second into a long pst ends the call well within a
second, and the next call in the same process runs normally."""
import os
import signal
import subprocess
import sys
import textwrap
import time

CHILD = textwrap.dedent("""
    import sys, stray
    scenario = sys.argv[1]
    print("tracing", flush=True)
    try:
        stray.pst(scenario, rays=10**10, angles="0:90:1", method="forward", threads=2)
        print("finished", flush=True)
        sys.exit(3)
    except KeyboardInterrupt:
        print("interrupted", flush=True)
    # The stop request is cleared: the next trace runs to its end.
    r = stray.pst(scenario, rays=2000, angles="10:20:10")
    print("after", len(r), flush=True)
    sys.exit(7)
""")


def test_sigint_raises_keyboard_interrupt_within_a_second(fast_scenario):
    p = subprocess.Popen([sys.executable, "-c", CHILD, fast_scenario], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True, env=dict(os.environ))
    assert p.stdout.readline().strip() == "tracing"
    time.sleep(1.0)
    assert p.poll() is None, "the long trace ended before the signal"
    start = time.monotonic()
    p.send_signal(signal.SIGINT)
    # KeyboardInterrupt within a second of the signal (the module checks every 100 ms and the
    # library stops within a block of paths) ...
    assert p.stdout.readline().strip() == "interrupted"
    assert time.monotonic() - start < 1.0
    # ... and the process, after a short second trace, ends within a couple of seconds.
    out, err = p.communicate(timeout=20)
    assert time.monotonic() - start < 3.0
    assert p.returncode == 7, (out, err)
    assert "finished" not in out and "after 2" in out
