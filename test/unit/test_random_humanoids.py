"""Random humanoids (urdf/gen_random_humanoid.py) the package has never seen: each test holds a general
cause that a seed of the generator revealed (the seed named), on that robot generated afresh, with its
YAML from make_robot_yaml untouched."""
import os
import sys

import pytest
import yaml

from dynamic_kick.robot_config import PACKAGE_ROOT, load_robot_config
from dynamic_kick.robot_yaml import make_robot_yaml_file

sys.path.insert(0, os.path.join(PACKAGE_ROOT, "urdf"))
import gen_random_humanoid  # noqa: E402
from robot_checks import assert_outcome_as_asked  # noqa: E402


def generate(seed, out, **maker):
    """(URDF path, the maker's YAML text) of the seed's robot written to `out` (maker: make_robot_yaml's
    options; check_ball_speed=False where a test plans only or stands the robot: the planner's
    max_kick_speed, without the simulated kicks that check it)."""
    urdf, _draw = gen_random_humanoid.build(seed, os.path.join(str(out), "meshes_%d" % seed))
    path = os.path.join(str(out), "random_%d.urdf" % seed)
    with open(path, "w") as fh:
        fh.write(urdf.xml("gen_random_humanoid.py, seed %d" % seed, "test"))
    return path, make_robot_yaml_file(path, **maker)


def assert_straight_kicks_plan(urdf, text, aheads=(1.25,)):
    """The YAML's straight kicks in front of each foot (these reaches ahead, 14/15 of max_kick_speed)
    plan, each with the foot it lies in front of (planning only)."""
    from dynamic_kick.controller import KickController, Sensors
    from dynamic_kick.engine import KickGoal
    from dynamic_kick.goal_places import GoalPlaces
    from dynamic_kick.kinematics import Kinematics
    from dynamic_kick.urdf_text import read_urdf
    robot = load_robot_config(yaml.safe_load(text))
    controller = KickController(robot, Kinematics(robot, read_urdf(urdf)))
    places = GoalPlaces.of(robot)
    for ahead in aheads:
        for aside in (-1.125, 1.125):
            plan = controller.plan_kick(KickGoal(*places.goal(ahead, aside, 0.0, 14 / 15)),
                                        Sensors(t=0.0, joints=dict(robot.standing_joints)))
            assert plan.kicking_foot == ("right" if aside < 0 else "left")
    return robot


def test_generator_draws_what_it_says():
    """Seeds differ in what the docstring promises: names, feet, meshes, sole frames, proportions."""
    draws = [gen_random_humanoid.Draw(s) for s in range(1, 41)]
    for key in ("names", "foot_kind", "sole_at", "shapes", "mesh_paths", "signs", "imu"):
        assert len({getattr(d, key) for d in draws}) >= 2, key
    heights = [d.height for d in draws]
    assert min(heights) < 0.6 and max(heights) > 1.1
    assert all(0.4 <= h <= 1.3 for h in heights)
    assert all(2 * d.hip_y <= 0.45 * d.leg + 1e-9 and 2 * d.hip_y - d.foot_width >= 0.006 - 1e-9 for d in draws)


def test_relative_mesh_paths_load_in_the_ik_and_the_simulation(tmp_path, capfd):
    """Seed 4: leg collision meshes named relative to the URDF (meshes_4/part_1.stl). The IK library gets
    the URDF as text and skipped them (the legs' collision check blind to the thighs and shanks), and
    the simulation's copy in a temp directory made pybullet fail ("Cannot load URDF file")."""
    pytest.importorskip("pybullet")
    from dynamic_kick.kinematics import Kinematics
    from dynamic_kick.sim import KidSim
    from dynamic_kick.urdf_text import read_urdf
    urdf, text = generate(4, tmp_path, check_ball_speed=False)
    with open(urdf) as fh:
        assert 'filename="meshes_4/' in fh.read()
    config = load_robot_config(yaml.safe_load(text))
    capfd.readouterr()
    Kinematics(config, read_urdf(urdf))
    assert "skipped" not in capfd.readouterr().err
    sim = KidSim(urdf, robot=config, imu_noise=False)
    try:
        sim.reset()
        for _ in range(200):
            sim.step()
        assert sim.torso_tilt() < 0.05
    finally:
        sim.close()


def test_a_small_robot_folding_beyond_its_ankle_gets_a_yaml_that_kicks(tmp_path):
    """Seed 3 (0.61 m, leg 0.30 m): lifting the flying sole to the ball's equator right beside the support
    foot needs more ankle pitch than its range, and the maker refused the robot ("the IK cannot reach the
    kick pose"). The kick pose is tried further ahead, where the foot meets the ball anyway; the YAML's
    straight kicks plan at 14/15 of its max_kick_speed (planning only)."""
    urdf, text = generate(3, tmp_path, check_ball_speed=False)
    assert "the sole 0.028 m ahead: the IK reaches it there" in text
    assert_straight_kicks_plan(urdf, text)


def test_a_robot_that_plans_no_straight_kick_is_told_why(tmp_path):
    """Seed 5 (hips 0.375 leg lengths apart, the hip roll 0.37 rad inward): standing on one foot with the
    trunk upright needs more hip roll than its range, so with the trunk kept upright (max_trunk_lean 0;
    the maker's default lean plans its kicks) no kick plans. The maker's YAML says so in a NOTE naming
    the joint, instead of advertising a top speed nothing reaches."""
    _urdf, text = generate(5, tmp_path, max_trunk_lean=0.0)
    note = next(line for line in text.splitlines() if line.startswith("# NOTE: no straight kick"))
    assert "HipRoll would need" in note
    assert "no straight kick plans at any speed with this YAML" in text


def test_a_wide_hipped_robot_stands_its_feet_under_the_hips(tmp_path):
    """Seed 6 (1.11 m, hips 0.35 leg lengths apart, 42 % of the mass in the legs): with the rule's stance
    (hip distance + half the sole width) the flying leg a stance out moves the centre of mass so far that
    the support leg runs out of hip and ankle roll, and no kick planned (0 of the quick grid's 84). The
    maker stands the feet under the hips instead and says so; straight kicks in front of each foot plan
    (planning only)."""
    urdf, text = generate(6, tmp_path, check_ball_speed=False)
    assert "# NOTE: the stance is the hip distance (the feet under the hips)" in text
    robot = assert_straight_kicks_plan(urdf, text, aheads=(0.9375, 1.25))
    assert robot.foot_distance < 0.19


# drawn once for this test (session 9), never tuned on, not changed after a failure. Seed 302 (1.27 m, hips 0.42
# leg lengths apart, the hip roll 0.40 rad inward) failed the first run: no straight kick plans (the support hip
# roll within joint_limit_margin of its inward limit: the upright trunk's limit); it was a strict expected failure
# until the trunk could lean over the support foot (session 10, trunk_lean.py).
UNSEEN_SEEDS = (301, 302, 303)


@pytest.mark.parametrize("seed", UNSEEN_SEEDS)
def test_an_unseen_humanoid_kicks_straight_with_its_made_yaml(seed, tmp_path):
    """What a team does with a new robot: make_robot_yaml on its URDF, untouched, then a straight kick in
    front of the right foot (kick_demo's place, 2/3 of the YAML's max_kick_speed) plans and, in the
    simulation (servo lag and leg self-collision on), the robot stays up, the legs do not touch, and the
    ball goes within 15 deg of straight at within 20 % of the speed asked."""
    pytest.importorskip("pybullet")
    from dynamic_kick.controller import KickController, Sensors
    from dynamic_kick.engine import KickGoal
    from dynamic_kick.goal_places import GoalPlaces
    from dynamic_kick.kinematics import Kinematics
    from dynamic_kick.sim import KidSim
    from dynamic_kick.sim_kick import run_kick
    from dynamic_kick.urdf_text import read_urdf
    urdf, text = generate(seed, tmp_path)
    assert "no straight kick" not in text, [line for line in text.splitlines() if line.startswith("# NOTE")]
    robot = load_robot_config(yaml.safe_load(text))
    kinematics = Kinematics(robot, read_urdf(urdf))
    goal = KickGoal(*GoalPlaces.of(robot).goal(1.25, -1.125, 0.0, 2 / 3))
    plan = KickController(robot, kinematics).plan_kick(goal, Sensors(t=0.0, joints=dict(robot.standing_joints)))
    assert plan.kicking_foot == "right"
    sim = KidSim(urdf, robot=robot)
    try:
        o = run_kick(sim, KickController(robot, kinematics), goal, seed=seed)
    finally:
        sim.close()
    assert_outcome_as_asked(o, goal)


def test_the_note_names_the_refused_kick_not_a_ball_lying_on_the_foot(tmp_path):
    """Seed 119 (hip roll 0.35 rad inward): with the trunk kept upright (max_trunk_lean 0) no straight kick
    plans at all, and the maker's nearest straight goal lies on the foot (the goal check refuses it where
    it lies): the NOTE named that ball ("would overlap the right foot") instead of what the planner refused
    the kicks for."""
    _urdf, text = generate(119, tmp_path, max_trunk_lean=0.0)
    note = next(line for line in text.splitlines() if line.startswith("# NOTE: no straight kick"))
    assert "would overlap" not in note and "l_hip_roll would come within" in note


def test_mesh_legs_that_touch_get_an_answer_not_an_abort(tmp_path):
    """Seed 903: STL leg meshes. FCL's signed distance of a pair with a mesh falls back on a collision query
    and asserts its contacts; a grazing pair gave none and the assertion killed the process (the survey; on
    a robot, the kick node) while planning 30 deg kicks of a ball between the feet. Planned in a child
    process: the answer must come back."""
    import subprocess
    urdf, text = generate(903, tmp_path, check_ball_speed=False)
    with open(os.path.join(str(tmp_path), "robot.yaml"), "w") as fh:
        fh.write(text)
    code = ("import math, yaml\n"
            "from dynamic_kick.controller import KickController, Sensors\n"
            "from dynamic_kick.engine import KickGoal, KickParams\n"
            "from dynamic_kick.kinematics import Kinematics\n"
            "from dynamic_kick.robot_config import load_robot_config\n"
            "from dynamic_kick.urdf_text import read_urdf\n"
            "robot = load_robot_config(yaml.safe_load(open(%r)))\n"
            "c = KickController(robot, Kinematics(robot, read_urdf(%r)), KickParams.from_dict(robot.kick_defaults))\n"
            "for x, y in ((0.105, 0.023), (0.107, 0.024), (0.108, 0.0234)):\n"
            "    try:\n"
            "        c.plan_kick(KickGoal(x, y, math.radians(30), 0.6), Sensors(t=0.0, joints=dict(robot.standing_joints)))\n"
            "        print('answer: planned')\n"
            "    except Exception as e:\n"
            "        print('answer: %%s %%s' %% (type(e).__name__, e))\n"
            % (os.path.join(str(tmp_path), "robot.yaml"), urdf))
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr[-600:]
    answers = [line for line in done.stdout.splitlines() if line.startswith("answer: ")]
    assert len(answers) == 3 and all(a in ("answer: planned",) or a.startswith("answer: GoalUnreachable")
                                     for a in answers), done.stdout + done.stderr[-600:]


def test_mesh_legs_through_each_other_are_refused(tmp_path):
    """Seed 903: STL leg meshes, whose pairs get FCL's unsigned distance (not the signed one, which
    aborted). Meshes that intersect must still count as colliding (distance 0, refused even at
    min_leg_distance 0):
    the flying sole slid sideways into the support sole, the legs through each other, is refused as a
    collision; beside it, well apart, the same pose passes."""
    from dynamic_kick.geometry import pose_matrix
    from dynamic_kick.kinematics import Kinematics
    from dynamic_kick.urdf_text import read_urdf
    urdf, text = generate(903, tmp_path, check_ball_speed=False)
    robot = load_robot_config(yaml.safe_load(text))
    with open(urdf) as fh:
        assert fh.read().count("<mesh ") >= 6     # the legs' links are meshes
    kin = Kinematics(robot, read_urdf(urdf))
    height = robot.kick_defaults["trunk_height"]

    def check(aside, min_leg_distance):
        trunk, foot = pose_matrix([0.0, aside / 2, height, 0, 0, 0]), pose_matrix([0.0, aside, 0.03, 0, 0, 0])
        return kin.validate_poses("left", trunk[None], foot[None], "kick", min_leg_distance)

    apart = check(-2.0 * robot.sole_width, 0.0)
    assert apart.ok, apart.reason
    for aside in (-0.5 * robot.sole_width, 0.0):        # soles half over each other, on top of each other
        for min_leg_distance in (0.0, 0.005):
            v = check(aside, min_leg_distance)
            # (the first pair found within min_leg_distance is named: at 0.0, only meshes that touch)
            assert not v.ok and v.kind == "collision" and v.distance <= min_leg_distance, (aside, v.reason)


def test_a_robot_whose_flying_leg_cannot_reach_a_stance_out_stands_its_feet_under_the_hips(tmp_path):
    """Seed 511 (0.50 m, hips 0.42 leg lengths apart): with the rule's stance the flying leg cannot hold its
    sole level a stance beside the support foot (its ankle roll beyond its range), and the maker refused
    the robot ("the IK cannot reach the kick pose") instead of trying the feet under the hips, as it does
    where no straight kick plans. Now the YAML stands them there, says why, and its straight kicks in front
    of each foot plan (planning only)."""
    urdf, text = generate(511, tmp_path, check_ball_speed=False)
    assert "the flying leg cannot hold its sole level beside the support foot" in text
    assert "no straight kick plans" not in text
    assert_straight_kicks_plan(urdf, text)
