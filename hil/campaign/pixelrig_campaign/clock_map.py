"""The run's clock: the map from wall time to simulated time, as few rows as keep it exact.

Every frame of the ground store carries a kernel receive time (wall ns); the criteria need
it on the simulated clock. The StepTicks give that map, one point per step, but a long run
has hundreds of thousands of them. Rows sampled every 0.2 s of wall time are not enough:
the simulated clock does not run at a steady rate. It stops while the plant holds a step
(fsw killed and started again, a cage_node restart), and it races at 30x between. A
straight line from the last sample before such a hold to the first after it puts the
hold's 2 s of wall time, and the 6 s of flight before it, in the wrong place. CI saw this
as 'no HkMode for 6.6 s from t = 52.4 s' (cubedealps_rig_faults, before its fsw restart):
the reports were all there, placed up to 5 s early.

ClockMap keeps a tick as a row only where the line through the kept rows would otherwise
pass further than tolerance_s from a tick in between (the swinging-door test: the slopes
from the last row that stay within tolerance of every tick since it form an interval; a
tick whose own slope falls outside it ends the segment at the tick before). So every tick
lies within tolerance_s of np.interp over the rows, and a steady stretch costs two rows."""
import math


class ClockMap:
    def __init__(self, tolerance_s=0.05):
        if not tolerance_s > 0:
            raise ValueError(f"tolerance_s must be > 0, not {tolerance_s!r}")
        self.tolerance_s = float(tolerance_s)
        self._rows = []          # [(wall ns, sim s)] kept
        self._last = None        # the newest tick, kept or not
        self._lo = -math.inf     # [s/ns] slopes from the last row within tolerance of every
        self._hi = math.inf      # tick since it

    def add(self, wall_ns, sim_s):
        """One StepTick, by its kernel receive time. Ticks come in wall-time order; one
        that is not later than the last (two at the same nanosecond) is not a new point."""
        point = (int(wall_ns), float(sim_s))
        if self._last is None:
            self._rows.append(point)
            self._last = point
            return
        if point[0] <= self._last[0]:
            return
        w0, s0 = self._rows[-1]
        slope = (point[1] - s0) / (point[0] - w0)
        if not self._lo <= slope <= self._hi:
            # A line from the last row to this tick misses one in between: the segment ends
            # at the tick before, which is a row from now on.
            if self._last != self._rows[-1]:
                self._rows.append(self._last)
            w0, s0 = self._rows[-1]
            self._lo, self._hi = -math.inf, math.inf
        dw = point[0] - w0
        self._lo = max(self._lo, (point[1] - self.tolerance_s - s0) / dw)
        self._hi = min(self._hi, (point[1] + self.tolerance_s - s0) / dw)
        self._last = point

    @property
    def last(self):
        """(wall ns, sim s) of the newest tick, or None."""
        return self._last

    def rows(self):
        """The map's rows, ending at the newest tick (a frame received after it is placed at
        it: np.interp holds the end value)."""
        rows = list(self._rows)
        if self._last is not None and rows[-1] != self._last:
            rows.append(self._last)
        return rows
