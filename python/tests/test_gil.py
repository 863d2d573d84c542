# The long calls release the GIL: while one thread solves a large map, another Python thread keeps
# running (it counts loop turns). With the GIL held the counter could not move during the solve.
import threading
import time

import numpy as np

import hfgrid


def test_solve_releases_the_gil():
    m = hfgrid.Map(np.zeros((256, 256), dtype=np.uint8))
    done = threading.Event()
    during = []

    def solve():
        hfgrid.solve(m, [(128, 128)], method="jacobi", tol=1e-9, max_iter=1500)
        done.set()

    def count():
        n = 0
        while not done.is_set():
            n += 1
            time.sleep(0)
        during.append(n)

    t0 = time.perf_counter()
    workers = [threading.Thread(target=solve), threading.Thread(target=count)]
    for w in workers:
        w.start()
    for w in workers:
        w.join(60)
    elapsed = time.perf_counter() - t0
    assert done.is_set()
    # a Python thread spinning freely makes well over a thousand turns in the solve's time
    assert elapsed > 0.05
    assert during[0] > 1000, (during, elapsed)
