"""Long calls release the GIL: a second Python thread runs while `simulate` integrates."""

import threading
import time

import epicyclic


def test_a_second_thread_makes_progress_during_a_long_simulate():
    # HHT-α with Δt = 1e-5 s over 4 s: 400 000 steps, a few tenths of a second of Rust work (at
    # main f79b251 the former 0.5 s, 50 000 steps, took ~0.06 s: too short for the test to tell)
    span = {}

    def work():
        span["start"] = time.perf_counter()
        span["result"] = epicyclic.simulate("paper", method="hht", dt_s=1e-5, t_end_s=4.0, output_dt_s=1e-3)
        span["end"] = time.perf_counter()

    ticks = []
    thread = threading.Thread(target=work)
    thread.start()
    while thread.is_alive():
        ticks.append(time.perf_counter())  # pure-Python work: needs the GIL for every iteration
        time.sleep(0.001)
    thread.join()
    start, end = span["start"], span["end"]
    assert end - start > 0.1, "the call was too short to tell"
    # a call that held the GIL would leave no tick strictly inside it (Python cannot preempt
    # compiled code that holds the GIL); the middle 80 % of the call is pure Rust
    margin = 0.1 * (end - start)
    inside = [t for t in ticks if start + margin < t < end - margin]
    assert len(inside) >= 10, (len(inside), end - start)
    assert span["result"].stats["accepted_steps"] >= 400000 - 1
