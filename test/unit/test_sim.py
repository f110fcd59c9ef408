"""KidSim in-process: standing, sensors, reset, ball rolling, determinism, goal validation."""
import math

import numpy as np
import pytest

from dynamic_kick.robot_config import load_robot_yaml
from dynamic_kick.sim import GRAVITY, KidSim

ROBOT = load_robot_yaml()
# joints by their role, from the robot's YAML (hip yaw, roll, pitch, knee, ankle pitch, roll per leg)
L_HIP_YAW, L_HIP_ROLL, L_HIP_PITCH, L_KNEE, L_ANKLE_PITCH, _L_ANKLE_ROLL = ROBOT.legs["left"].joints
R_HIP_YAW, _R_HIP_ROLL, _R_HIP_PITCH, R_KNEE, _R_ANKLE_PITCH, _R_ANKLE_ROLL = ROBOT.legs["right"].joints


def other_joint(sim):
    """A joint that is not a leg's (a head or arm servo)."""
    return next(n for n in sim.joint_names if n not in ROBOT.leg_joints)


@pytest.fixture(scope="module")
def standing():
    """30 s of sim time standing in the default pose; sensor samples after 1 s of settling."""
    sim = KidSim(robot=ROBOT, imu_noise=True, seed=1)
    samples = {"tilt": [], "sum": [], "cop_l": [], "cop_r": [], "acc": [], "gyro": [], "loads": [], "joints": []}
    n = int(round(30.0 / sim.time_step))
    for k in range(n):
        sim.step()
        if sim.time < 1.0 or k % 10:
            continue
        samples["tilt"].append(sim.torso_tilt())
        left, right = sim.foot_pressure()
        samples["sum"].append(sum(left) + sum(right))
        samples["cop_l"].append(sim.cop("left"))
        samples["cop_r"].append(sim.cop("right"))
        samples["loads"].append((sum(left), sum(right)))
        names, pos, _vel, _eff = sim.joint_states()
        samples["joints"].append(dict(zip(names, pos)))
        _, gyro, acc = sim.imu()
        samples["acc"].append(acc)
        samples["gyro"].append(gyro)
    yield sim, samples
    sim.close()


def test_stands_30s(standing):
    sim, s = standing
    assert sim.time == pytest.approx(30.0)
    assert max(s["tilt"]) < math.radians(5)
    mg = sim.total_mass() * GRAVITY
    assert np.all(np.abs(np.array(s["sum"]) - mg) < 0.03 * mg)


def test_cop_inside_soles(standing):
    """The centres of pressure the foot sensors give, against the physics: standing still, the two feet's
    CoPs weighted by their loads fall on the centre of mass's ground projection (static equilibrium;
    the CoM from the URDF's masses at the measured joints). A sensor order, cleat layout or load split
    that is wrong moves the measured CoP off it (the CoP is clamped to the cleats' rectangle, so lying
    inside the sole alone could not fail)."""
    from dynamic_kick.kinematics import Kinematics
    from dynamic_kick.robot_config import DEFAULT_URDF
    with open(DEFAULT_URDF) as f:
        kin = Kinematics(ROBOT, f.read())
    errors = []
    for cop_l, cop_r, (load_l, load_r), joints in zip(s_of(standing, "cop_l"), s_of(standing, "cop_r"),
                                                        s_of(standing, "loads"), s_of(standing, "joints")):
        assert cop_l is not None and cop_r is not None
        for c in (cop_l, cop_r):
            assert abs(c[0]) <= ROBOT.sole_length / 2 and abs(c[1]) <= ROBOT.sole_width / 2
        left, right = kin.soles_in_base(joints)
        right_in_left = np.linalg.inv(left) @ right
        r = (right_in_left @ np.array([cop_r[0], cop_r[1], 0.0, 1.0]))[:2]
        net = (load_l * np.array(cop_l) + load_r * r) / (load_l + load_r)
        errors.append(np.linalg.norm(net - kin.com_in_support("left", joints)[:2]))
    assert np.median(errors) < 0.002, "the measured CoP is %.1f mm from the CoM's projection" % (
        1e3 * np.median(errors))
    assert max(errors) < 0.005


def s_of(standing, key):
    return standing[1][key]


def test_imu_reads_gravity(standing):
    _, s = standing
    acc = np.array(s["acc"])
    mean = acc.mean(axis=0)
    assert np.linalg.norm(mean - [0, 0, GRAVITY]) < 0.2
    assert acc.std(axis=0).max() > 0.01          # the noise is on
    assert np.abs(np.array(s["gyro"]).mean(axis=0)).max() < 0.01


def test_imu_without_noise_is_exact():
    sim = KidSim(robot=ROBOT, imu_noise=False)
    for _ in range(500):
        sim.step()
    q, gyro, acc = sim.imu()
    assert acc[2] == pytest.approx(GRAVITY, abs=0.05)
    assert abs(acc[0]) < 0.05 and abs(acc[1]) < 0.05
    assert np.abs(gyro).max() < 0.01
    assert np.linalg.norm(q) == pytest.approx(1.0)
    sim.close()


def test_reset_places_robot_and_ball():
    sim = KidSim(robot=ROBOT, imu_noise=False)
    x, y, yaw = 1.0, -0.5, 0.7
    sim.reset(robot_pose=(x, y, yaw), ball_position=(0.25, 0.05))
    fx, fy, fyaw = sim.base_footprint()
    assert (fx, fy, fyaw) == pytest.approx((x, y, yaw), abs=1e-6)
    c, s = math.cos(yaw), math.sin(yaw)
    bpos, bvel = sim.ball_state()
    assert bpos == pytest.approx((x + 0.25 * c - 0.05 * s, y + 0.25 * s + 0.05 * c, 0.07), abs=1e-6)
    for side in ("left", "right"):
        sole = sim.link_pose(ROBOT.legs[side].sole)[0]
        assert sole[2] == pytest.approx(0.0, abs=1e-3)
    assert sim.torso_tilt() < 1e-6
    for _ in range(250):
        sim.step()
    assert sim.base_footprint()[:2] == pytest.approx((x, y), abs=3e-3)
    assert sim.ball_state()[0][:2] == pytest.approx(bpos[:2], abs=1e-3)   # resting ball stays
    # a rolling ball: velocity given in the robot's frame
    sim.reset(robot_pose=(0, 0, math.pi / 2), ball_position=(0.3, 0), ball_velocity=(-1.0, 0))
    bpos, bvel = sim.ball_state()
    assert bpos[:2] == pytest.approx((0.0, 0.3), abs=1e-6)
    assert bvel[:2] == pytest.approx((0.0, -1.0), abs=1e-6)
    sim.close()


def test_ball_rolling_deceleration():
    sim = KidSim(robot=ROBOT, imu_noise=False)
    sim.reset(ball_position=(0.5, 1.0), ball_velocity=(2.0, 0.0))
    samples = []
    for k in range(1000):
        sim.step()
        if k % 50 == 0:
            samples.append((sim.time, np.linalg.norm(sim.ball_state()[1][:2])))
    t, v = np.array(samples).T
    decel = -np.polyfit(t, v, 1)[0]
    assert 0.2 <= decel <= 0.4, decel
    sim.close()


def _run_sequence(seed):
    sim = KidSim(robot=ROBOT, imu_noise=True, seed=seed)
    sim.reset(ball_position=(0.2, 0.0), ball_velocity=(0.5, 0.3))
    out = []
    for k in range(600):
        a = 0.15 * math.sin(2 * math.pi * 1.0 * sim.time)
        stand = ROBOT.standing_joints
        sim.set_joint_goals({L_HIP_PITCH: stand.get(L_HIP_PITCH, 0.0) - a, L_KNEE: stand.get(L_KNEE, 0.0) + 2 * a,
                             L_ANKLE_PITCH: stand.get(L_ANKLE_PITCH, 0.0) - a, other_joint(sim): a})
        if k == 300:
            sim.push((5.0, 0.0, 0.0), 0.1)
        sim.step()
        (pos, q), _ = sim.robot_state()
        out.append(list(pos) + list(q) + sim.joint_states()[1] + list(sim.ball_state()[0])
                   + list(sim.imu()[2]) + sim.foot_pressure()[0])
    sim.close()
    return np.array(out)


def test_deterministic():
    a = _run_sequence(3)
    b = _run_sequence(3)
    assert np.array_equal(a, b)


def test_reset_is_deterministic():
    sim = KidSim(robot=ROBOT, imu_noise=False)
    runs = []
    for _ in range(2):
        sim.reset(ball_position=(0.2, 0.0))
        sim.set_joint_goals({R_KNEE: 1.2})
        for _ in range(200):
            sim.step()
        runs.append(np.array(sim.joint_states()[1] + list(sim.robot_state()[0][0])))
    assert np.array_equal(runs[0], runs[1])
    sim.close()


def test_validate_joint_goals():
    sim = KidSim(robot=ROBOT, imu_noise=False)
    assert sim.validate_joint_goals([L_KNEE, R_HIP_YAW], [1.0, 0.2]) is None
    assert "unknown" in sim.validate_joint_goals([L_KNEE + "e"], [1.0])
    assert sim.validate_joint_goals([L_KNEE], [float("nan")]) is not None
    assert sim.validate_joint_goals([L_KNEE], [float("inf")]) is not None
    assert "limits" in sim.validate_joint_goals([L_KNEE], [sim.limits[L_KNEE][0] - 0.5])
    assert sim.validate_joint_goals([L_KNEE, R_KNEE], [1.0]) is not None
    before = sim.joint_goals()
    with pytest.raises(ValueError):
        sim.set_joint_goals({L_KNEE: 1.0, R_KNEE: sim.limits[R_KNEE][1] + 1.0})
    assert sim.joint_goals() == before      # refused whole
    sim.set_joint_goals({L_KNEE: 1.0})
    assert sim.joint_goals()[L_KNEE] == 1.0
    sim.close()


def test_servo_tracks_goal_with_lag():
    sim = KidSim(robot=ROBOT, imu_noise=False)
    joint = other_joint(sim)
    sim.set_joint_goals({joint: 1.0})
    names = sim.joint_states()[0]
    i = names.index(joint)
    for _ in range(25):       # 50 ms: moving, not there yet (velocity limit 6.6 rad/s)
        sim.step()
    mid = sim.joint_states()[1][i]
    assert 0.05 < mid < 0.95
    for _ in range(500):
        sim.step()
    assert sim.joint_states()[1][i] == pytest.approx(1.0, abs=0.01)
    sim.close()


def _combined_cop_x(sim, steps=500):
    for _ in range(steps):
        sim.step()
    f = np.array(sim.foot_pressure())          # (2, 4), cleats FL FR BL BR
    x = np.array([[p[0] for p in ROBOT.cleat_positions(side)] for side in ("left", "right")])
    return float((f * x).sum() / f.sum())


def test_push_and_mass_offset():
    sim = KidSim(robot=ROBOT, imu_noise=False)
    m0 = sim.total_mass()
    x0 = _combined_cop_x(sim)
    sim.push((40.0, 0.0, 0.0), 0.3)
    tilt = 0.0
    for _ in range(1000):
        sim.step()
        tilt = max(tilt, sim.torso_tilt())
    assert tilt > math.radians(5)      # a strong push tilts (or topples) the robot
    sim.close()
    sim = KidSim(robot=ROBOT, imu_noise=False, torso_mass_offset=(1.0, (0.08, 0.0, 0.1)))
    assert sim.total_mass() == pytest.approx(m0 + 1.0, abs=1e-6)
    x1 = _combined_cop_x(sim)
    # the CoM (and so the standing CoP) moves forward by about 1.0 * 0.08 / 8.5 = 9 mm
    assert x1 - x0 == pytest.approx(1.0 * 0.08 / (m0 + 1.0), abs=0.004)
    sim.close()


def test_render(tmp_path):
    sim = KidSim(robot=ROBOT, imu_noise=False)
    path = sim.render(str(tmp_path / "stand.png"), width=160, height=120)
    from PIL import Image
    img = np.array(Image.open(path))
    assert img.shape[:2] == (120, 160)
    assert img.std() > 10
    sim.close()


def test_standing_robot_does_not_spin(standing):
    # point contacts of the cleats have no torsional friction; without friction anchors the robot
    # turned 17 deg in 30 s while standing
    _, s = standing
    assert abs(np.array(s["gyro"])[:, 2].mean()) < 1e-3


def test_legs_collide_with_each_other():
    """The legs are solid to each other (a plan whose legs cross would look fine otherwise); the
    standing pose touches nowhere, and only pairs in contact by construction are excluded."""
    sim = KidSim(robot=ROBOT, imu_noise=False)
    for _ in range(200):
        sim.step()
    assert sim.leg_contacts() == []
    for a, b in sim.excluded_pairs:
        # excluded: links touching in the standing pose, never a pair across the legs
        assert not (a[0] != b[0] and {a[0], b[0]} == {"l", "r"}), (a, b)
    # swing the left leg in under the right one: hip roll inward and the foot turned in
    goals = {L_HIP_ROLL: -0.45, L_HIP_YAW: -0.6, L_HIP_PITCH: -0.9, L_KNEE: 1.2}
    sim.set_joint_goals(goals)
    touched = set()
    for _ in range(500):
        sim.step()
        touched.update(sim.leg_contacts())
    assert touched, "the left leg passed through the right one"
    assert all(a.startswith("l_") and b.startswith("r_") for a, b in touched)


def test_imu_noise_is_a_function_of_the_tick():
    """The same seed gives the same noise at the same tick, however often the IMU was read (a ROS node
    reads it every tick, an in-process run only while it kicks)."""
    readings = []
    for every in (1, 7):
        sim = KidSim(robot=ROBOT, imu_noise=True)
        sim.reset(seed=42)
        for k in range(70):
            sim.step()
            if k % every == 0:
                sim.imu()
        readings.append(sim.imu())
    assert readings[0] == readings[1]
    other = KidSim(robot=ROBOT, imu_noise=True)
    other.reset(seed=43)
    for _ in range(70):
        other.step()
    assert other.imu()[1] != readings[0][1]


def test_pressure_without_cleat_shapes(tmp_path):
    """A robot whose feet touch the ground with a plain plate (no cleat collision shapes) still reads
    its weight on the four sensors of each foot, and the centre of pressure lies under the foot."""
    import xml.etree.ElementTree as ET
    from dynamic_kick.robot_config import DEFAULT_URDF
    tree = ET.parse(DEFAULT_URDF)
    root = tree.getroot()
    cleats = {c for leg in ROBOT.legs.values() for c in leg.cleats}
    ankles = {leg.joints[-1] for leg in ROBOT.legs.values()}
    feet = {j.find("child").get("link") for j in root.iter("joint") if j.get("name") in ankles}
    soles = {leg.sole for leg in ROBOT.legs.values()}
    sole_z = {j.find("parent").get("link"): float(j.find("origin").get("xyz").split()[2])
              for j in root.iter("joint") if j.find("child").get("link") in soles}
    for link in root.iter("link"):
        if link.get("name") in cleats:
            for c in link.findall("collision"):
                link.remove(c)
        if link.get("name") in feet:            # the plate's bottom on the sole plane
            for c in link.findall("collision"):
                o = c.find("origin")
                x, y, z = (float(v) for v in o.get("xyz").split())
                size = [float(v) for v in c.find("geometry/box").get("size").split()]
                o.set("xyz", "%g %g %g" % (x, y, sole_z[link.get("name")] + size[2] / 2))
    path = tmp_path / "no_cleats.urdf"
    tree.write(path)
    sim = KidSim(urdf_path=str(path), robot=ROBOT, imu_noise=False)
    for _ in range(500):
        sim.step()
    left, right = sim.foot_pressure()
    assert sum(left) + sum(right) == pytest.approx(sim.total_mass() * GRAVITY, rel=0.05)
    assert min(left) > 1.0 and min(right) > 1.0         # all four sensors of each foot loaded
    for side in ("left", "right"):
        x, y = sim.cop(side)
        assert abs(x) <= ROBOT.cleat_x and abs(y) <= ROBOT.cleat_y
    assert sim.torso_tilt() < math.radians(2)


def test_torso_is_the_yaml_s_or_the_heaviest_link():
    from dynamic_kick.robot_config import DEFAULT_URDF
    from dynamic_kick.sim_urdf import heaviest_link
    assert heaviest_link(DEFAULT_URDF) == "torso"
    sim = KidSim(robot=ROBOT, imu_noise=False)
    assert sim.torso_link == (ROBOT.torso or "torso")


# ============================================================================ realism

def test_realism_levels_differ_from_ideal_and_are_repeatable():
    from dynamic_kick.realism import Faults
    ideal = KidSim(robot=ROBOT, realism="ideal")
    assert ideal.faults == Faults()
    robot = KidSim(robot=ROBOT, realism="robot")
    f = robot.faults
    assert f.command_delay > 0 and f.backlash > 0 and f.torque_speed and f.link_mass and f.joint_offset
    robot.reset(seed=5)
    assert robot.faults == f                    # "robot" is always the same robot
    rnd = KidSim(robot=ROBOT, realism="randomized")
    rnd.reset(seed=1)
    a = rnd.faults
    rnd.reset(seed=2)
    assert rnd.faults != a                      # another seed, another robot
    rnd.reset(seed=1)
    assert rnd.faults == a                      # the same seed, the same robot
    with pytest.raises(ValueError, match="realism"):
        KidSim(robot=ROBOT, realism="pretty")


def test_a_fault_switched_off_alone_leaves_the_same_robot_otherwise():
    """FaultSelection: the seed's robot with one kind of fault off (or only one on), every other
    value as drawn: how a fall is traced to its fault (tools/fall_causes.py)."""
    from dynamic_kick.realism import FaultSelection, Faults
    whole = KidSim(robot=ROBOT, realism="randomized")
    whole.reset(seed=3)
    off = KidSim(robot=ROBOT, realism=FaultSelection("randomized", off=("joint_offset", "pressure")))
    off.reset(seed=3)
    alone = KidSim(robot=ROBOT, realism=FaultSelection("randomized", only=("backlash",)))
    alone.reset(seed=3)
    a, b, c = whole.faults, off.faults, alone.faults
    assert a.joint_offset and not b.joint_offset and np.all(b.cell_gain == 1.0) and not b.dead_cells.any()
    assert b.link_mass == a.link_mass and b.command_delay == a.command_delay and b.backlash == a.backlash
    assert c.backlash == a.backlash > 0 and c == Faults(backlash=a.backlash)
    names, pos, _v, _e = off.joint_states()
    joint = ROBOT.legs["left"].joints[4]
    assert pos[names.index(joint)] == pytest.approx(ROBOT.standing_joints.get(joint, 0.0), abs=2e-3)
    with pytest.raises(ValueError, match="kinds"):
        FaultSelection("randomized", off=("springs",))


def test_realistic_servos_lag_and_read_off_by_their_zero():
    """A goal reaches the servo command_delay late and joint_states are state_delay old, so the
    reading moves later than on the ideal robot; it reads the encoder's zero offset; the robot's mass
    differs from its URDF's."""
    ideal = KidSim(robot=ROBOT, realism="ideal", imu_noise=False)
    real = KidSim(robot=ROBOT, realism="robot", imu_noise=False)
    joint = ROBOT.legs["left"].joints[0]
    first_move = {}
    for name, sim in (("ideal", ideal), ("real", real)):
        for _ in range(100):
            sim.step()
        names, pos, _v, _e = sim.joint_states()
        before = pos[names.index(joint)]
        sim.set_joint_goals({joint: before + 0.3})
        for k in range(1, 60):
            sim.step()
            names, pos, _v, _e = sim.joint_states()
            if abs(pos[names.index(joint)] - before) > 0.01:
                first_move[name] = k
                break
    delay_ticks = round((real.faults.command_delay + real.faults.state_delay) / real.time_step)
    assert first_move["real"] - first_move["ideal"] >= delay_ticks - 1
    standing = ROBOT.standing_joints.get(joint, 0.0)
    offset = real.faults.joint_offset[joint]
    names, pos, _v, _e = KidSim(robot=ROBOT, realism="robot", imu_noise=False).joint_states()
    assert pos[names.index(joint)] == pytest.approx(standing + offset, abs=2e-3)
    assert abs(real.total_mass() - ideal.total_mass()) > 1e-3


def test_realistic_servo_brakes_a_fast_swing_with_its_stall_torque():
    """Torque falling with speed bounds a motor driving along its motion; one that overshot its aim
    brakes with its stall torque (the back-EMF adds to the supply): a servo at its top speed sent back
    to where it is stops within what it travels in its command delay, plus a degree, not swinging on
    at a twentieth of its torque."""
    sim = KidSim(robot=ROBOT, realism="robot", imu_noise=False)
    joint = other_joint(sim)
    names = sim.joint_states()[0]
    i = names.index(joint)
    lo, hi = sim.limits[joint]
    for _ in range(100):
        sim.step()
    start = sim.joint_states()[1][i]
    far = hi if hi - start > start - lo else lo
    sim.set_joint_goals({joint: far})
    stop, top, beyond, driving, braking, before = None, 0.0, 0.0, [], [], 0.0
    effort, vmax = sim.effort[joint], sim.velocity_limit[joint]
    for _ in range(500):
        sim.step()
        _, pos, vel, eff = sim.joint_states()
        q, v, torque = pos[i], vel[i], eff[i]
        before, speed = abs(v), before         # the torque of a tick is bound by the speed it began with
        if stop is None:
            top = max(top, abs(v))
            driving.append((speed, abs(torque)))
            if abs(q - start) > 0.5 * abs(far - start):
                stop = q
                sim.set_joint_goals({joint: stop})
            continue
        beyond = max(beyond, (q - stop) * math.copysign(1.0, far - start))
        if speed > 0.5 * vmax:
            braking.append(abs(torque))
    assert stop is not None and top > 0.9 * vmax
    assert max(s for s, _ in driving) > 0.9 * vmax
    assert all(t <= effort * max(0.05, 1.0 - s / vmax) + 0.02 * effort for s, t in driving)
    assert braking and max(braking) > 0.6 * effort      # driving at over half its top speed: under half
    travel = top * (sim.faults.command_delay + sim.time_step)
    assert 0.0 < beyond < travel + math.radians(1.0)
    sim.close()


def test_realistic_pressure_cells_read_off_the_true_load():
    real = KidSim(robot=ROBOT, realism="robot", imu_noise=False)
    for _ in range(300):
        real.step()
    left, right = real.foot_pressure()
    f = real.faults
    assert not np.allclose(f.cell_gain, 1.0) and not np.allclose(f.cell_bias, 0.0)
    # the sum still tells the weight roughly (gains within +-20 %), the cells differ from an ideal foot's
    assert sum(left) + sum(right) == pytest.approx(real.total_mass() * GRAVITY, rel=0.3)


def _bodies(sim):
    """Per pybullet link of the robot (-1 the base): (mass, centre of mass, inertia tensor about it) in the world."""
    import pybullet
    p, out = sim._p, {}
    for i in range(-1, p.getNumJoints(sim.body)):
        info = p.getDynamicsInfo(sim.body, i)
        if i < 0:
            pos, orn = p.getBasePositionAndOrientation(sim.body)
        else:
            pos, orn = p.getLinkState(sim.body, i, computeForwardKinematics=1)[:2]
        R = np.array(pybullet.getMatrixFromQuaternion(orn)).reshape(3, 3)
        name = p.getBodyInfo(sim.body)[0].decode() if i < 0 else p.getJointInfo(sim.body, i)[12].decode()
        out[name] = (info[0], np.array(pos), R @ np.diag(info[2]) @ R.T)
    return out


def test_merged_fixed_links_keep_the_robot():
    """merge_fixed_links: the links on fixed joints (soles, toes, cleats, IMU, camera) merged into their
    parents give each rigid body the mass, centre of mass and inertia of its parts, the frames where
    they were, the same IMU readings, and legs that still collide with each other."""
    whole = KidSim(robot=ROBOT, imu_noise=False, merge_fixed_links=False)
    merged = KidSim(robot=ROBOT, imu_noise=False, merge_fixed_links=True)
    assert merged._p.getNumJoints(merged.body) < whole._p.getNumJoints(whole.body)
    assert merged.total_mass() == pytest.approx(whole.total_mass(), abs=1e-9)
    parts, bodies = _bodies(whole), _bodies(merged)
    for name, (m, c, inertia) in bodies.items():
        group = [name] + [n for n, (carrier, _T) in merged._merged.items() if carrier == name]
        ms = sum(parts[n][0] for n in group)
        cs = sum(parts[n][0] * parts[n][1] for n in group) / ms
        I = sum(parts[n][2] + parts[n][0] * (np.dot(parts[n][1] - cs, parts[n][1] - cs) * np.eye(3)
                                              - np.outer(parts[n][1] - cs, parts[n][1] - cs)) for n in group)
        assert m == pytest.approx(ms, rel=1e-9), name
        assert np.allclose(c, cs, atol=1e-9), name
        assert np.allclose(inertia, I, atol=1e-9), name
    for frame in (ROBOT.legs["left"].sole, ROBOT.legs["right"].sole, ROBOT.imu_frame, merged.torso_link):
        a, b = whole.link_pose(frame), merged.link_pose(frame)
        assert np.allclose(a[0], b[0], atol=1e-9) and np.allclose(a[1], b[1], atol=1e-9), frame
    assert np.allclose(np.concatenate(whole.imu()), np.concatenate(merged.imu()), atol=1e-9)
    # the IMU frame's velocity from its carrier's: the frame's own motion
    merged.set_joint_goals({L_HIP_PITCH: -0.5})
    for _ in range(50):
        x0 = np.array(merged.link_pose(ROBOT.imu_frame)[0])
        merged.step()
        x1 = np.array(merged.link_pose(ROBOT.imu_frame)[0])
    assert np.allclose(merged._imu_vel, (x1 - x0) / merged.time_step, atol=2e-3)
    # the legs are as solid to each other as before
    merged.reset()
    merged.set_joint_goals({L_HIP_ROLL: -0.45, L_HIP_YAW: -0.6, L_HIP_PITCH: -0.9, L_KNEE: 1.2})
    touched = set()
    for _ in range(500):
        merged.step()
        touched.update(merged.leg_contacts())
    assert touched and all(a.startswith("l_") and b.startswith("r_") for a, b in touched)
    whole.close()
    merged.close()


def test_the_imu_s_yaw_drifts_by_its_gyro_bias():
    """An IMU without a compass integrates its gyro's bias into its yaw: on a randomized robot the
    orientation's yaw runs off the true one by the bias's vertical part x the time since the reset,
    its roll and pitch do not."""
    from dynamic_kick.geometry import yaw_of_quaternion
    from dynamic_kick.controller import roll_pitch_of_quaternion
    sim = KidSim(robot=ROBOT, realism="randomized")
    seed = next(s for s in range(100) if (sim.reset(seed=s) or abs(sim.faults.gyro_bias[2]) > 0.01))
    for _ in range(1000):
        sim.step()
    q = sim.imu()[0]
    true_q = sim._imu_link[0]
    elapsed = (sim._steps - sim._reset_step) * sim.time_step
    drift = math.atan2(math.sin(yaw_of_quaternion(*q) - yaw_of_quaternion(*true_q)),
                       math.cos(yaw_of_quaternion(*q) - yaw_of_quaternion(*true_q)))
    assert drift == pytest.approx(sim.faults.gyro_bias[2] * elapsed, abs=0.01)
    assert abs(drift) > 0.015
    np.testing.assert_allclose(roll_pitch_of_quaternion(*q), roll_pitch_of_quaternion(*true_q), atol=0.02)
