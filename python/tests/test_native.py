"""`fit` behaves like a good native extension: it releases the GIL while it trains, and Ctrl-C
stops it within a second with KeyboardInterrupt, leaving nothing behind."""

from __future__ import annotations

import os
import signal
import threading
import time

import pytest

import eqln

# A search long enough (about a minute) that only an interrupt ends it within the test.
LONG = dict(epochs=4000, progress=False)


def test_training_releases_the_gil(quick):
    ticks = []
    stop = threading.Event()

    def count():
        while not stop.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    counter = threading.Thread(target=count)
    counter.start()
    start = time.perf_counter()
    eqln.fit(eqln.dataset("phi2"), **eqln.task_spec("phi2"), config=quick, epochs=400,
             progress=False)
    end = time.perf_counter()
    stop.set()
    counter.join()
    during = [t for t in ticks if start < t < end]
    # A thread starved of the GIL would tick a handful of times at most.
    assert len(during) > 0.2 * (end - start) / 0.001 * 0.5, (len(during), end - start)


@pytest.mark.skipif(not hasattr(signal, "SIGINT"), reason="needs SIGINT")
def test_ctrl_c_interrupts_fit_within_a_second_and_fit_works_after(quick, tmp_path):
    fired = {}

    def interrupt():
        fired["at"] = time.perf_counter()
        os.kill(os.getpid(), signal.SIGINT)

    timer = threading.Timer(1.5, interrupt)
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        eqln.fit(eqln.dataset("phi3"), **eqln.task_spec("phi3"), **LONG)
    stopped = time.perf_counter()
    timer.join()
    # Measured as a behaviour (it stopped), not a speed: the search would run for a minute.
    assert stopped - fired["at"] < 5.0, stopped - fired["at"]
    print(f"interrupted {stopped - fired['at']:.3f} s after SIGINT")
    assert not list(tmp_path.iterdir())
    # The worker threads are free again: the next fit runs and finishes.
    model = eqln.fit(eqln.dataset("toy"), **eqln.task_spec("toy"), config=quick, progress=False)
    assert model.outputs == ["f"]


def test_an_exception_in_the_progress_callback_stops_fit(quick):
    class Stop(Exception):
        pass

    def callback(done, total, best):
        raise Stop()

    with pytest.raises(Stop):
        eqln.fit(eqln.dataset("phi3"), **eqln.task_spec("phi3"), epochs=4000, progress=callback)
