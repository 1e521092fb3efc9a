"""The numba threads of a run: a fixed count, or chosen piece by piece by measured speed.

numba's OpenMP layer spins while its threads wait at the end of each parallel loop (about ten
a step). On a machine whose cores other programs use, a waiting thread burns its share and
the one it waits for is descheduled in the middle of a step: the example scene's 0.5 s took
0.45-0.5 s on one thread and 0.5-10 s on two with both cores busy. A passive wait
(``OMP_WAIT_POLICY=passive``) avoids that but costs a wake-up of about 70 µs a loop on an idle
virtual machine (the example on two threads: 0.46 → 2.0 s; one thread 0.67 s), and a short
spin (:mod:`mifluid.jit` sets ``GOMP_SPINCOUNT``) only makes the collapse rarer. So by
default the run measures: it runs in pieces of about :data:`PIECE_SECONDS`, on one thread
first, tries all threads on a quarter piece now and then, and keeps whichever went faster.
A probe that loses waits twice as many pieces before the next, so a busy machine costs a
few short probes; an idle one finds its cores after about 0.5 s and checks one thread again
now and then (the load changes). The numbers of a run do not depend on the thread count
(every sum is in an order fixed by the lists), so the choice changes the speed only.
"""

import contextlib
import time

from ..jit import checked_threads, numba

# Wall time a piece of a run aims at (s): long against the call's overhead (about 50 µs),
# short enough that a probe on a busy machine costs little.
PIECE_SECONDS = 0.02
# The first probe of all threads (after about 0.5 s: a short run stays on one thread, and on
# a busy machine a probe costs little), then the pieces between probes of the other count
# (doubled after each lost probe, up to MOST_BETWEEN).
FIRST_PROBE = 25
PROBE_EVERY = 8
MOST_BETWEEN = 512


class Threads:
    """The thread count of each piece of a run: ``fixed`` (a count), or None to choose by
    speed between one thread and ``most`` (default: the threads numba is set to now, all
    cores unless a caller, the workflow's job or a test worker, set fewer)."""

    def __init__(self, fixed=None, most=None):
        self.fixed = None if fixed is None else checked_threads(int(fixed))
        self.most = numba.get_num_threads() if most is None else checked_threads(most)
        self.current = self.fixed or 1
        self.rates = {}                       # steps per second, last measured, per count
        self.steps = {}                       # steps run, per count
        self.piece_steps = 1                  # the next piece's length in steps (adapted)
        self.pieces = 0
        self.between = PROBE_EVERY
        self.next_probe = FIRST_PROBE         # the piece that tries the other count

    @property
    def adaptive(self):
        return self.fixed is None and self.most > 1

    @contextlib.contextmanager
    def kept(self):
        """numba's parallel kernels on the run's current count inside (a frame's energies and
        loads, the forces asked for), its own count restored after."""
        before = numba.get_num_threads()
        numba.set_num_threads(self.current)
        try:
            yield
        finally:
            numba.set_num_threads(before)

    def count(self):
        """The thread count for the next piece (and it is set for numba)."""
        count = self.current
        if self.adaptive and self.pieces == self.next_probe:
            count = self.most if self.current == 1 else 1
        numba.set_num_threads(count)
        return count

    def limit(self, steps):
        """At most this many of ``steps`` in the next piece (a probe: a quarter piece)."""
        if not self.adaptive:
            return steps
        probe = self.pieces == self.next_probe
        return min(steps, max(1, self.piece_steps // 4) if probe else self.piece_steps)

    def done(self, count, steps, seconds):
        """A piece of ``steps`` steps on ``count`` threads took ``seconds``: keep the faster
        count, and aim the next piece at :data:`PIECE_SECONDS`."""
        self.steps[count] = self.steps.get(count, 0) + steps
        if not self.adaptive or steps <= 0:
            return
        probe = self.pieces == self.next_probe
        self.pieces += 1
        rate = steps / seconds if seconds > 0.0 else float("inf")
        if self.pieces > 1:                   # the first piece compiles and builds the lists
            self.rates[count] = rate
        if not probe:
            self.piece_steps = max(1, int(min(rate * PIECE_SECONDS, 4096)))
        else:
            other = self.rates.get(self.current)
            if other is not None and count in self.rates and self.rates[count] > other:
                self.current = count          # the probe won: stay; check back as often
                self.between = PROBE_EVERY
            else:
                self.between = min(2 * self.between, MOST_BETWEEN)
            self.next_probe = self.pieces + self.between

    def used(self):
        """The threads the run used, in words: 'on 2 threads', or 'on 1-2 threads (2 for
        93 % of the steps, chosen by speed)'."""
        counts = {count: steps for count, steps in self.steps.items() if steps > 0}
        if not counts:
            return f"on {self.current} thread{'s' * (self.current > 1)}"
        if len(counts) == 1:
            (count,) = counts
            how = " (chosen by speed)" if self.adaptive else ""
            return f"on {count} thread{'s' * (count > 1)}{how}"
        most = max(counts, key=counts.get)
        share = 100 * counts[most] / sum(counts.values())
        return (f"on {min(counts)}-{max(counts)} threads ({most} for {share:.0f} % of the "
                "steps, chosen by speed)")


def timed(threads, run):
    """``run()`` for one piece on the thread count ``threads`` chooses, numba's own count
    restored after it; returns what ``run`` returns (its first item: the steps it did)."""
    before = numba.get_num_threads()
    count = threads.count()
    started = time.perf_counter()
    try:
        result = run()
    finally:
        numba.set_num_threads(before)
    threads.done(count, result[0], time.perf_counter() - started)
    return result
