"""Long calls release the GIL, report progress, and stop at Ctrl-C or an exception raised by the
progress callback."""

import os
import signal
import threading
import time

import pytest

import rectatlas


@pytest.fixture(scope="module")
def bunny(shared_meshes):
    return rectatlas.read_mesh(str(shared_meshes / "stanford-bunny.obj"))


def test_progress_reports_the_stages(sphere):
    stages = []
    rectatlas.make_atlas(*sphere, resolution=64, progress=lambda s, f: stages.append(s))
    assert stages[0] == "repairing" and "clustering" in stages and "packing" in stages


def test_an_exception_from_the_callback_stops_the_call(sphere):
    class Stop(Exception):
        pass

    def stop(stage, fraction):
        if stage == "packing":
            raise Stop(stage)

    with pytest.raises(Stop, match="packing"):
        rectatlas.make_atlas(*sphere, resolution=64, progress=stop)


def test_the_gil_is_released(bunny):
    ticks = 0
    done = threading.Event()

    def work():
        rectatlas.make_atlas(bunny.vertices, bunny.faces, threads=1)
        done.set()

    worker = threading.Thread(target=work)
    worker.start()
    while not done.is_set():
        ticks += 1
        time.sleep(0.001)
    worker.join()
    # About one tick a millisecond while the atlas is made on the other thread.
    assert ticks > 200


def test_ctrl_c_stops_a_long_call(bunny):
    start = time.monotonic()
    rectatlas.make_atlas(bunny.vertices, bunny.faces, threads=1)
    whole = time.monotonic() - start
    timer = threading.Timer(0.2 * whole, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    start = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        rectatlas.make_atlas(bunny.vertices, bunny.faces, threads=1)
    timer.join()
    assert time.monotonic() - start < 0.8 * whole
    # The module is still usable afterwards.
    assert rectatlas.make_atlas(bunny.vertices, bunny.faces, threads=1).metrics
