"""How far ahead a goal replanned beside a running kick takes over (the timer drive, where the
control loop never waits for a plan).

A replan starts from the running plan's state `lead` s after the snapshot it was planned from, and
the running plan goes on until then; a replan ready later than that is too late to take over. A
fixed lead fails wherever planning is slower than it: a robot whose cores are busy with vision and
walking, or a replan the search takes long for. So the lead follows what replans took on this robot,
snapshot to commit: the slowest of the last few times a margin, never below MIN_LEAD (a quiet
machine keeps the old 0.1 s) nor above MAX_LEAD (beyond it the kick would be near its contact; the
engine refuses a take-over it can no longer make in time in any case)."""
from collections import deque

MIN_LEAD = 0.1      # s
MAX_LEAD = 0.5      # s
MARGIN = 1.5        # the lead over the slowest recent replan
MEMORY = 8          # replans remembered


class ReplanLead:
    def __init__(self, minimum: float = MIN_LEAD, maximum: float = MAX_LEAD, margin: float = MARGIN,
                 memory: int = MEMORY):
        self.minimum, self.maximum, self.margin = minimum, maximum, margin
        self.took = deque(maxlen=memory)     # s from snapshot to commit of the last replans

    def record(self, seconds: float):
        """A replan beside a running kick took this long from its snapshot to its commit."""
        if seconds >= 0.0:
            self.took.append(seconds)

    @property
    def lead(self) -> float:
        """s ahead of its snapshot a replan should take over."""
        slowest = max(self.took, default=0.0)
        return min(self.maximum, max(self.minimum, self.margin * slowest))
