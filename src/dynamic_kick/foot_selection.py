"""Which foot kicks: the paper's Eq. (1) inside a corridor, the ball's side outside it (Sect. 3.2).

The engine then checks that the chosen foot can really reach the kick (IK and self-collision) and falls
back to the other foot when it cannot — the original picked feet that could not reach."""
import math

# a direction given as a quaternion comes back a hair off 45 degrees: within this it counts as 45
FRONT_KICK_LIMIT = math.pi / 4 + 1e-6


def eq1_foot(alpha: float, beta: float) -> str:
    """Eq. (1): alpha is the angle of the ball's position vector, beta the kick direction's angle."""
    return "left" if beta - alpha < 0 else "right"


def select_kicking_foot(ball_x: float, ball_y: float, kick_yaw: float, corridor_width: float) -> str:
    """Preferred kicking foot for a ball at (ball_x, ball_y) in base_footprint kicked towards kick_yaw."""
    if abs(ball_y) > corridor_width / 2.0:
        return "left" if ball_y > 0 else "right"
    return eq1_foot(math.atan2(ball_y, ball_x), kick_yaw)


def preferred_face(kick_yaw: float) -> str:
    """Sect. 3.4, the 45 degree rule: the foot's front within 45 degrees of the x axis, its side
    beyond."""
    return "front" if abs(kick_yaw) <= FRONT_KICK_LIMIT else "side"


def faces(kick_yaw: float, max_turn: float):
    """The faces of the foot that may push the ball, the 45 degree rule's first; the other one too when
    the foot need not turn by more than max_turn (rad) for it (near 45 degrees both are as easy)."""
    first = preferred_face(kick_yaw)
    other = "side" if first == "front" else "front"
    return [first] + ([other] if abs(foot_yaw(kick_yaw, other)) <= max_turn + 1e-9 else [])


def foot_yaw(kick_yaw: float, face: str = "") -> float:
    """The foot's yaw for a face (default: the 45 degree rule's): the front faces the kick direction
    (yaw = kick direction), or a side does (the kick direction minus or plus 90 degrees)."""
    if (face or preferred_face(kick_yaw)) == "front":
        return kick_yaw
    return kick_yaw - math.copysign(math.pi / 2, kick_yaw)


def contact_point_in_foot(kick_yaw: float, plate, along: float = 0.0, face: str = ""):
    """The point of the flying foot's plate (a FootPlate, in its sole frame) that touches the ball: on
    the toe edge for a front kick, on the side edge that faces the kick direction for a side kick.
    `along` moves it along that edge (a flat edge pushes the ball along its normal wherever it touches),
    so the foot can keep clear of the support foot."""
    return plate.face_point(face or preferred_face(kick_yaw), kick_yaw, along)
