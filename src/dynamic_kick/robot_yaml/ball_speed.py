"""The YAML's max_kick_speed, checked in the simulation: the speed the robot advertises must be one at
which the ball leaves at the speed asked. The planner's checks (kick_speed.py) bound the foot's speed by
the servos' speed limits and the leg's torque on the run-up; they do not see what the ball takes from the
foot. On unseen humanoids the top speed they allow sent the ball at 0.62-0.78 of the asked (session 12,
`tools/trace_kick.py`): a 7.5 kg robot's foot reached 0.79 of its planned 1.91 m/s with no ball there
at all (its run-up needed 1.8 x the acceleration its hip pitch's torque gives), and a 2 kg robot's
light leg (0.14 kg of effective mass at the foot against the 0.205 kg ball) was stopped to 0.58 of its
speed at the touch and not brought back before the follow-through, while its slower kicks came out at
0.98-1.07 of the asked. kick_demo's four kicks (straight in front of each foot and +-15 degrees, at its
1.25 reach) are simulated at the top speed (in-process, lockstep, the ideal robot, as kick_benchmark
kicks) as kick_demo asks them, at DEMO_FRACTION of the top speed; where one that hits the ball sends it
below MIN_BALL_FRACTION of the asked, the top speed is bisected down to the fastest at which none does. Plain Python (the simulation and the engine)."""
import os
import tempfile
from typing import List, Optional, Tuple

MIN_BALL_FRACTION = 0.9    # of the asked speed: the ball at the top speed leaves at least this fast
LOWEST_FRACTION = 0.5      # of the planner's top speed: the bisection's lower end
STEPS = 3                  # bisection steps (the top speed to 1/16 of the range, 3 % of it)
AFTER = 0.5                # s each kick is watched past its end
DEMO_FRACTION = 14 / 15    # of max_kick_speed: kick_demo's speed (at the top itself the sim's standing robot
# may plan none of them, and nothing is measured)
DEMO_GOALS = ((1.25, -1.125, 0.0), (1.25, 1.125, 0.0), (1.25, -1.125, 15.0), (1.25, 1.125, -15.0))
# (ahead, aside, kick direction in degrees) in goal_places' units: kick_demo's first four kicks


class BallSpeeds:
    """kick_demo's kicks simulated on the robot of a YAML text and a URDF file (one simulation world for
    every speed: the speed is the kicks' max_kick_speed, as a parameter)."""

    def __init__(self, yaml_text: str, urdf_path: str):
        from ..evaluation import Worker
        fd, path = tempfile.mkstemp(suffix=".yaml")
        try:
            with os.fdopen(fd, "w") as fh:
                fh.write(yaml_text)
            self.worker = Worker(robot_yaml=path, urdf=urdf_path)
        finally:
            os.unlink(path)

    def fractions(self, speed: float, goals=DEMO_GOALS, below: Optional[float] = None) -> List[Optional[float]]:
        """The ball's speed over the asked one (DEMO_FRACTION of `speed`, the max_kick_speed they plan with)
        for each goal; None where the kick did not plan, missed the ball or fell (not the ball's speed: the planner
        and the balance say so). below: stop after the first kick whose ball is slower than this."""
        import math
        from dataclasses import replace
        from ..engine import KickGoal
        from ..evaluation import task
        from ..sim_kick import run_kick
        from ..goal_places import GoalPlaces
        from ..kick_params import KickParams
        robot = self.worker.robot
        places = GoalPlaces.of(robot, replace(KickParams.from_dict(robot.kick_defaults), max_kick_speed=speed))
        out = []
        for i, (ahead, aside, deg) in enumerate(goals):
            goal = KickGoal(places.x(ahead), places.y(aside), math.radians(deg), DEMO_FRACTION * speed)
            t = task("dynamic", (goal.ball_x, goal.ball_y, goal.kick_yaw, goal.kick_speed), seed=i + 1,
                     params=dict(max_kick_speed=speed, max_com_shift=0.0))   # as kick_speed.py
            # watched AFTER s past the kick's end, not kick_benchmark's 2 s: the ball's top speed is
            # reached at the contact, and a robot going over is past UPRIGHT_LIMIT by then
            r = run_kick(self.worker.sim(t["friction"], None), self.worker.controller(t), goal, after=AFTER,
                         seed=t["seed"])
            hit = r.status == "kicked" and r.ball_hit and not r.fell
            out.append(r.ball_speed / goal.kick_speed if hit else None)
            if below is not None and out[-1] is not None and out[-1] < below:
                break
        return out

    def slowest(self, speed: float) -> Optional[float]:
        """The slowest ball over the asked among the kicks at `speed` that hit it (None: none did); the
        kicks stop at the first below MIN_BALL_FRACTION."""
        known = [f for f in self.fractions(speed, below=MIN_BALL_FRACTION) if f is not None]
        return min(known) if known else None


def top_ball_speed(yaml_text: str, urdf_path: str, top: float, speeds=None) -> Tuple[float, Optional[str]]:
    """(m/s, why it is below `top` or None): the fastest max_kick_speed, up to `top` (the planner's), at
    which none of kick_demo's four kicks (at DEMO_FRACTION of it) that hits the ball sends it below
    MIN_BALL_FRACTION of the asked, on
    the robot of the YAML text (its max_kick_speed aside) and the URDF file. (top, None) where the kicks
    at `top` are fast enough or none hits the ball; (top, a reason) where even LOWEST_FRACTION of it is
    too slow (the speed is not what the ball loses then: the YAML says so, and keeps the planner's top).
    speeds: a BallSpeeds (or a stand-in with its slowest)."""
    speeds = speeds or BallSpeeds(yaml_text, urdf_path)
    at_top = speeds.slowest(top)
    if at_top is None or at_top >= MIN_BALL_FRACTION:
        return top, None
    why = ("with max_kick_speed %.2f m/s a kick of kick_demo (at %.0f %% of it) sent the ball at %.2f of the asked in "
           "the simulation" % (top, 100 * DEMO_FRACTION, at_top))
    lo = LOWEST_FRACTION * top
    at_lo = speeds.slowest(lo)
    if at_lo is not None and at_lo < MIN_BALL_FRACTION:
        return top, why + " (%.2f at %.2f m/s: measure kick_speed_gain)" % (at_lo, lo)
    hi = top
    for _ in range(STEPS):
        mid = (lo + hi) / 2
        slowest = speeds.slowest(mid)
        if slowest is not None and slowest < MIN_BALL_FRACTION:
            hi = mid
        else:
            lo = mid
    return lo, why
