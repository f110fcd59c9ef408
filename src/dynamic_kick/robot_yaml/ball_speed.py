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
below MIN_BALL_FRACTION of the asked, or one falls or misses the ball, the top speed is bisected down to the
fastest at which none does (a kick that falls at a speed is no speed to advertise; one that does not plan is
the planner's refusal, which bounds the speed already). Every trial kick starts from the same state: a new
simulation world (its clock at 0), a new kinematics and controller, the same noise seed, so a robot's top
speed does not depend on what was simulated before it. Plain Python (the simulation and the engine)."""
import os
import tempfile
from typing import Optional, Tuple

MIN_BALL_FRACTION = 0.9    # of the asked speed: the ball at the top speed leaves at least this fast
LOWEST_FRACTION = 0.5      # of the planner's top speed: the bisection's lower end
STEPS = 3                  # bisection steps (the top speed to 1/16 of the range, 3 % of it)
AFTER = 0.5                # s each kick is watched past its end
DEMO_FRACTION = 14 / 15    # of max_kick_speed: kick_demo's speed (at the top itself the sim's standing robot
# may plan none of them, and nothing is measured)
DEMO_GOALS = ((1.25, -1.125, 0.0), (1.25, 1.125, 0.0), (1.25, -1.125, 15.0), (1.25, 1.125, -15.0))
# (ahead, aside, kick direction in degrees) in goal_places' units: kick_demo's first four kicks


FELL, MISSED = "fell", "missed the ball"   # a trial kick's outcome where it is no ball speed (else the
# ball's speed over the asked, a float; None: the kick did not plan)


def kick_name(goal) -> str:
    """A kick of DEMO_GOALS as the maker's NOTE names it: "the +15 deg kick in front of the right foot"."""
    _ahead, aside, deg = goal
    return "the %s kick in front of the %s foot" % ("straight" if deg == 0 else "%+.0f deg" % deg,
                                                   "right" if aside < 0 else "left")


class BallSpeeds:
    """kick_demo's kicks simulated on the robot of a YAML text and a URDF file (the speed is the kicks'
    max_kick_speed, as a parameter). Each kick is a trial of its own: a new simulation world, kinematics
    and controller, its noise seeded by the goal's place in DEMO_GOALS alone."""

    def __init__(self, yaml_text: str, urdf_path: str):
        from ..evaluation import Worker
        fd, path = tempfile.mkstemp(suffix=".yaml")
        try:
            with os.fdopen(fd, "w") as fh:
                fh.write(yaml_text)
            self.worker = Worker(robot_yaml=path, urdf=urdf_path)
        finally:
            os.unlink(path)

    def kick(self, goal, t):
        """One trial kick (a KickOutcome) from the same state as every other: the simulation's clock, its
        noise and servo state, the IK's warm start and the controller's filters all new."""
        from ..kinematics import Kinematics
        from ..sim import KidSim
        from ..sim_kick import run_kick
        from ..urdf_text import read_urdf
        w = self.worker
        w.kinematics = Kinematics(w.robot, read_urdf(w.urdf))
        sim = KidSim(w.urdf, robot=w.robot, ground_friction=t["friction"], realism=t["realism"])
        try:
            # watched AFTER s past the kick's end, not kick_benchmark's 2 s: the ball's top speed is
            # reached at the contact, and a robot going over is past UPRIGHT_LIMIT by then
            return run_kick(sim, w.controller(t), goal, after=AFTER, seed=t["seed"])
        finally:
            sim.close()

    def kicks(self, speed: float, goals=DEMO_GOALS, stop=False) -> list:
        """Each goal's kick with max_kick_speed `speed` (at DEMO_FRACTION of it): the ball's speed over the
        asked, FELL, MISSED, or None where the kick did not plan (the planner says why). stop: after the
        first kick that fell, missed or sent the ball below MIN_BALL_FRACTION."""
        import math
        from dataclasses import replace
        from ..engine import KickGoal
        from ..evaluation import task
        from ..goal_places import GoalPlaces
        from ..kick_params import KickParams
        robot = self.worker.robot
        places = GoalPlaces.of(robot, replace(KickParams.from_dict(robot.kick_defaults), max_kick_speed=speed))
        out = []
        for i, (ahead, aside, deg) in enumerate(goals):
            goal = KickGoal(places.x(ahead), places.y(aside), math.radians(deg), DEMO_FRACTION * speed)
            t = task("dynamic", (goal.ball_x, goal.ball_y, goal.kick_yaw, goal.kick_speed), seed=i + 1,
                     params=dict(max_kick_speed=speed, max_com_shift=0.0, max_swing_turn=0.0))   # as kick_speed.py
            r = self.kick(goal, t)
            if r.status != "kicked":
                out.append(None)
            elif r.fell:
                out.append(FELL)
            elif not r.ball_hit:
                out.append(MISSED)
            else:
                out.append(r.ball_speed / goal.kick_speed)
            if stop and failure(out[-1]):
                break
        return out


def failure(outcome) -> bool:
    """A trial kick that counts against its speed: it fell, missed the ball or sent it too slow."""
    return outcome in (FELL, MISSED) or (outcome is not None and outcome < MIN_BALL_FRACTION)


def _verdict(speeds, speed: float) -> Optional[Tuple[object, str]]:
    """None where kick_demo's kicks at max_kick_speed `speed` that planned all hit the ball, stayed up and
    sent it at MIN_BALL_FRACTION of the asked or faster; else the first that did not: (its outcome, "the
    straight kick in front of the right foot fell")."""
    for goal, outcome in zip(DEMO_GOALS, speeds.kicks(speed, stop=True)):
        if failure(outcome):
            what = outcome if isinstance(outcome, str) else "sent the ball at %.2f of the asked" % outcome
            return outcome, "%s %s" % (kick_name(goal), what)
    return None


def top_ball_speed(yaml_text: str, urdf_path: str, top: float, speeds=None) -> Tuple[float, Optional[str]]:
    """(m/s, why it is below `top` or None): the fastest max_kick_speed, up to `top` (the planner's), at
    which each of kick_demo's four kicks (at DEMO_FRACTION of it) that plans hits the ball, stays up and
    sends it at MIN_BALL_FRACTION of the asked or faster, on the robot of the YAML text (its
    max_kick_speed aside) and the URDF file. (top, None) where the kicks at `top` do or none plans;
    (top, a reason) where even LOWEST_FRACTION of it sends a ball slow (the speed is not what loses it: the
    YAML says so, and keeps the planner's top); a fall or miss there is said and the bisection goes on.
    The reason names each speed tried that failed, the kick and what it did. speeds: a BallSpeeds (or a stand-in with its kicks)."""
    speeds = speeds or BallSpeeds(yaml_text, urdf_path)
    first = _verdict(speeds, top)
    if first is None:
        return top, None
    why = ("kick_demo's kicks (at %.0f %% of max_kick_speed) in the simulation: with max_kick_speed %.2f m/s %s"
           % (100 * DEMO_FRACTION, top, first[1]))
    lo = LOWEST_FRACTION * top
    at_lo = _verdict(speeds, lo)
    if at_lo is not None and at_lo[0] not in (FELL, MISSED):     # slow at half speed too: not the speed's
        return top, why + "; at %.2f m/s too %s (measure kick_speed_gain)" % (lo, at_lo[1])
    if at_lo is not None:
        # a fall or a miss at half speed too: not the speed's (falls are not monotonic in it: a slower kick
        # can balance worse); the bisection still finds where the faster kicks do as asked, and the NOTE says
        why += "; at %.2f m/s too %s (not the speed's: see the robot's balance and where the foot meets the ball)" \
            % (lo, at_lo[1])
    hi = top
    for _ in range(STEPS):
        mid = (lo + hi) / 2
        failed = _verdict(speeds, mid)
        if failed is not None:
            hi = mid
            why += "; at %.2f m/s %s" % (mid, failed[1])
        else:
            lo = mid
    return lo, why
