"""The reach benchmark's heat map: each refused goal's foot reasons name the limit (the letters of
reach_plot.LIMITS), the cells count the planned share per ball place and direction, and the picture is
drawn."""
import math

from dynamic_kick.reach_plot import LIMITS, cells, draw, limit_counts, limit_of


def row(x, y, deg, status, reason=""):
    return dict(goal=dict(ball_x=x, ball_y=y, kick_yaw=math.radians(deg), kick_speed=1.0), status=status,
                reason=reason)


SPAN = "left foot: the left leg would have to reach 0.367 m from hip to ankle at the end pose, it spans 0.339 m"
COLLIDE = "right foot: the legs would collide in phase windup: sample 3: the legs would intersect by 0.004 m"
GROUND = "right foot: the flying foot's plate would come within 0.010 m of the ground in phase kick"


def test_each_reason_names_its_limit():
    assert limit_of(SPAN) == "S" and limit_of(COLLIDE) == "C" and limit_of(GROUND) == "G"
    assert limit_of("left foot: RHipPitch's torque (8.4 N m) cannot speed the leg up") == "T"
    assert limit_of("left foot: LAnklePitch would come within 0.05 rad of its limit in phase windup") == "L"
    assert limit_of("something new") == "?"
    assert len({letter for letter, _, _ in LIMITS}) == len(LIMITS)


def test_cells_count_the_planned_share_and_the_limits(tmp_path):
    rows = [row(0.2, 0.1, 45, "planned"), row(0.2, 0.1, 45, "unreachable", SPAN + "; " + COLLIDE),
            row(0.2, 0.1, 45, "unreachable", SPAN + "; " + COLLIDE), row(0.2, -0.1, 45, "rejected", "overlaps"),
            row(0.2, 0.1, -45, "planned")]
    c = cells(rows)
    planned, total, limits = c[45][(0.2, 0.1)]
    assert (planned, total) == (1, 3) and limits == {"S": 2, "C": 2}
    assert (0.2, -0.1) not in c[45] and c[-45][(0.2, 0.1)][:2] == (1, 1)
    assert limit_counts(rows) == {"S": 2, "C": 2}
    path = tmp_path / "map.png"
    draw(rows, str(path), "test")
    assert path.stat().st_size > 1000
