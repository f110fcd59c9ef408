"""The kick node's goal side (a mixin of scripts/kick_node's KickNode): actionlib goals in, planned on
a thread of their own, answered through actionlib; cancels; the goal's frame through tf; the IK
node's check_trajectory as the last word of a plan (~final_check:=ik_node).

Goals are never planned inside actionlib's callback (it holds actionlib's lock, so feedback and status
would wait behind the plan). Of several waiting goals only the newest is planned; the others are
answered REJECTED, "replaced by a newer goal before it was planned". Lock order, one way everywhere:
the node's lock, then nothing; actionlib calls are made after it is released. The node's lock is not
held while a goal is planned (in either drive); a kick's first command is given as soon as its plan
is committed, before the goal is answered.

Uses the node's `lock`, `session` (KickSession), `controller`, `robot`, `drive`, `tf_buffer`,
`handles`, `waiting` and `waiting_cv`, `last_step_stamp` and `joints_stamp`, `tick_held`, `fallen`
and `fallen_pub`, `plan_marker_pub`, `sole_of`, `check_srv`, `last_feedback`, its `try_step`,
`control_step` and `run`, and GoalTimelines' `mark`, `answer` and `close_timeline`."""
import math
import time

import rospy
import tf2_geometry_msgs  # noqa: F401  (registers geometry_msgs types with tf2)
import tf2_ros
from geometry_msgs.msg import PointStamped
from std_msgs.msg import Bool

from dynamic_kick.engine import GoalRejected, GoalUnreachable, KickGoal
from dynamic_kick.goal_timing import GoalTimeline
from dynamic_kick.kick_session import ABORTED, REJECTED, UNREACHABLE, GoalEvent, direction_in_base
from dynamic_kick.msg import KickFeedback, KickResult
from dynamic_kick.ros.conversions import check_request
from dynamic_kick.ros.goal_timelines import MAX_TIMELINES
from dynamic_kick.ros.markers import clear_markers, plan_markers
from dynamic_kick.srv import CheckTrajectory

def rotate_vector(q, v):
    """The vector v rotated by the unit quaternion q = (x, y, z, w)."""
    x, y, z, w = q
    # v + 2 w (u x v) + 2 u x (u x v), u = (x, y, z)
    ux = (y * v[2] - z * v[1], z * v[0] - x * v[2], x * v[1] - y * v[0])
    uux = (y * ux[2] - z * ux[1], z * ux[0] - x * ux[2], x * ux[1] - y * ux[0])
    return tuple(v[i] + 2 * w * ux[i] + 2 * uux[i] for i in range(3))


class GoalHandling:
    # ------------------------------------------------------------ answers (outside the node's lock)
    def tell(self, events):
        """Goal events of the session -> actionlib (outside the node's lock)."""
        for e in events:
            gh = self.handles.get(e.goal_id)
            if gh is None:
                continue
            res = KickResult(code=e.code, reason=e.reason)
            if e.status == "accepted":
                gh.set_accepted(e.reason)
                if self.fallen:
                    self.fallen = False
                    self.fallen_pub.publish(Bool(data=False))
                continue
            if e.status == "rejected":
                gh.set_rejected(res, e.reason)
            elif e.status == "succeeded":
                gh.set_succeeded(res, e.reason)
            elif e.status == "canceled":
                gh.set_canceled(res, e.reason)
            else:
                gh.set_aborted(res, e.reason)
            self.handles.pop(e.goal_id, None)

    def publish_feedback(self, goal_id, feedback, stabilizer_mode):
        gh = self.handles.get(goal_id)
        if gh is None:
            return
        phase, percent, foot, to_contact = feedback
        gh.publish_feedback(KickFeedback(phase=phase, percent_done=percent, kicking_foot=foot,
                                         time_to_contact=to_contact, stabilizer=stabilizer_mode))

    # ------------------------------------------------------------ reachability through the IK node
    def check_with_ik_node(self, samples):
        req = check_request(samples, self.sole_of)
        try:
            res = self.check_srv(req)
        except rospy.ServiceException as e:
            # the IK node restarted or the connection broke: reconnect for the next goal
            self.check_srv = rospy.ServiceProxy("check_trajectory", CheckTrajectory, persistent=True)
            return False, "the IK node's check_trajectory failed: %s" % e
        if res.reachable:
            return True, ""
        s = samples[res.first_unreachable] if 0 <= res.first_unreachable < len(samples) else samples[-1]
        return False, "the legs cannot reach the planned pose in phase %s (t=%.2f s): %s" % (
            s.phase, s.t - samples[0].t, res.reason)

    # ------------------------------------------------------------ actions
    def goal_in_footprint(self, msg):
        """(KickGoal, None) or (None, reason) for a goal message: the ball through tf, the direction as
        the goal's yaw composed with its frame's rotation, wrapped."""
        g = msg
        numbers = [g.ball_position.x, g.ball_position.y, g.ball_position.z, g.kick_direction.x,
                   g.kick_direction.y, g.kick_direction.z, g.kick_direction.w, g.kick_speed,
                   g.ball_velocity.x, g.ball_velocity.y, g.ball_velocity.z, g.kick_distance]
        if not all(math.isfinite(v) for v in numbers):
            return None, "the goal holds NaN or infinite numbers"
        q = g.kick_direction
        norm = math.sqrt(q.x ** 2 + q.y ** 2 + q.z ** 2 + q.w ** 2)
        if abs(norm - 1.0) > 1e-3:
            return None, "kick_direction must be a unit quaternion (its norm is %.4f)" % norm
        frame = g.header.frame_id.lstrip("/") or self.robot.base_footprint
        ball = PointStamped(header=g.header, point=g.ball_position)
        ball.header.frame_id = frame
        rotation = (0.0, 0.0, 0.0, 1.0)
        if frame != self.robot.base_footprint:
            try:
                tf = self.tf_buffer.lookup_transform(self.robot.base_footprint, frame, rospy.Time(0),
                                                     rospy.Duration(0.2))
            except (tf2_ros.LookupException, tf2_ros.ConnectivityException,
                    tf2_ros.ExtrapolationException) as e:
                return None, "cannot transform the goal from frame %r to %s: %s" % (
                    frame, self.robot.base_footprint, e)
            ball = tf2_geometry_msgs.do_transform_point(ball, tf)
            r = tf.transform.rotation
            rotation = (r.x, r.y, r.z, r.w)
        try:
            yaw = direction_in_base((q.x, q.y, q.z, q.w), rotation)
        except GoalRejected as e:
            return None, str(e)
        # the ball's velocity: rotated into base_footprint (a vector: the frame's rotation only)
        vx, vy = rotate_vector(rotation, (g.ball_velocity.x, g.ball_velocity.y, g.ball_velocity.z))[:2]
        stamp = g.header.stamp.to_sec() if not g.header.stamp.is_zero() else None
        return KickGoal(ball.point.x, ball.point.y, yaw, g.kick_speed, ball_vx=vx, ball_vy=vy,
                        kick_distance=g.kick_distance, stamp=stamp), None

    def on_goal(self, gh):
        """actionlib's goal callback (it holds actionlib's lock): hand the goal to the planner."""
        received = time.monotonic()
        gid = gh.get_goal_id().id
        with self.lock:
            self.handles[gid] = gh
            self.timelines[gid] = GoalTimeline(gid, received)
            while len(self.timelines) > MAX_TIMELINES:     # goals whose path never ended (a bug)
                self.timelines.pop(next(iter(self.timelines)))
        with self.waiting_cv:
            self.waiting.append((gh, received))
            self.waiting_cv.notify()

    def plan_goals(self):
        """The planner thread: the newest waiting goal, planned; older waiting goals are answered."""
        while not rospy.is_shutdown():
            with self.waiting_cv:
                while not self.waiting and not rospy.is_shutdown():
                    self.waiting_cv.wait(0.5)
                if not self.waiting:
                    continue
                (gh, received), older = self.waiting.pop(), list(self.waiting)
                self.waiting.clear()
            for old, _t in older:
                gid = old.get_goal_id().id
                if self.session.is_cancel_requested(gid):
                    event = GoalEvent(gid, "canceled", ABORTED, "canceled before the kick started; nothing moved")
                else:
                    event = GoalEvent(gid, "rejected", REJECTED, "replaced by a newer goal before it was planned")
                self.session.forget(gid)
                self.answer([event])
                self.close_timeline(gid)
            gid = gh.get_goal_id().id
            try:
                self.handle_goal(gh, received)
            except Exception as e:     # a bug must not leave the goal (or the planner) hanging
                rospy.logerr("dynamic_kick: planning failed: %r", e)
                self.answer([GoalEvent(gid, "rejected", REJECTED, "the kick node failed to plan it: %r" % e)])
            self.close_timeline(gid)

    def handle_goal(self, gh, received):
        gid = gh.get_goal_id().id
        self.mark(gid, "picked")
        if self.session.is_cancel_requested(gid):
            self.session.forget(gid)
            self.answer([GoalEvent(gid, "canceled", ABORTED, "canceled before the kick started; nothing moved")])
            return
        goal, reason = self.goal_in_footprint(gh.get_goal())
        self.mark(gid, "checked")
        if goal is None:
            self.answer([GoalEvent(gid, "rejected", REJECTED, reason)])
            return
        start = time.monotonic()
        events, after = self.plan_goal(gid, goal)
        planned = time.monotonic()
        self.answer(events)                # the first command is out; then the answer, the log, the markers
        self.run(after)
        where = ""
        if self.session.last_planning is not None:
            wall, on_cpu = self.session.last_planning[:2]
            where = ", of it planning %.1f ms, %.1f ms on the CPU, in the %s" % (
                wall * 1e3, on_cpu * 1e3, "planner process" if self.session.planner is not None else "node")
        self.report(goal, events, "%.1f ms after it arrived (the plan %.1f ms%s)"
                    % ((planned - received) * 1e3, (planned - start) * 1e3, where))
        self.mark(gid, "reported")

    def plan_goal(self, gid, goal):
        """Plan the goal beside the control loop and start it: (events, the actionlib calls of the
        first control step). The first command is given as soon as the plan is committed, if the
        controller says it is due (a kick from standing), in this thread. On a robot (timer drive)
        the loop never waits: a re-aimed kick takes over `session.replan_lead` ahead (what replans
        took here: replan_lead.py), the running plan goes on until then; a replan too late to take
        over is made once more, from a new snapshot, with the lead it needed. In lockstep the tick the
        simulation waits on is held while the goal is planned (its sensors are taken in, it is not
        answered), then answered: with the kick's first command, or, if none is due, as the loop
        would have."""
        lockstep = self.drive == "joint_states"
        try:
            for attempt in (1, 2):
                with self.lock:
                    if lockstep:
                        stamp = self.last_step_stamp if self.last_step_stamp is not None else self.joints_stamp
                        t = stamp.to_sec() if stamp is not None else 0.0
                        self.tick_held = True
                    else:
                        t = rospy.Time.now().to_sec()
                    snap = self.session.snapshot(t)
                self.mark(gid, "snapshot")
                prepared = self.session.prepare(gid, goal, snap, lead=0.0 if lockstep else self.session.replan_lead.lead)
                self.mark_plan(gid, prepared)
                with self.lock:
                    events = self.session.commit(prepared, now=None if lockstep else rospy.Time.now().to_sec(),
                                                 retry_late=attempt == 1)
                    if not any(e.status == "late" for e in events):
                        self.mark(gid, "committed")
                        if gid in self.timelines and self.controller.first_command_due and any(
                                e.goal_id == gid and e.status == "accepted" and not e.same for e in events):
                            self.timelines[gid].expects_command = True
                        return events, self.held_step(lockstep)
                # too slow for the lead it had: once more, from now, with the lead it has learned
                rospy.logwarn("kick goal %s %s; planned again %.0f ms ahead", goal, events[0].reason,
                              self.session.replan_lead.lead * 1e3)
            raise GoalRejected("re-planning came too late twice")   # commit(retry_late=False) never says "late"
        except (GoalRejected, GoalUnreachable) as e:
            self.mark_plan(gid, e)
            code = UNREACHABLE if isinstance(e, GoalUnreachable) else REJECTED
            with self.lock:
                return [GoalEvent(gid, "rejected", code, str(e))], self.held_step(lockstep)
        finally:
            if self.tick_held:         # a bug on the way: the held tick is answered all the same
                with self.lock:
                    self.tick_held = False
                    after = self.try_step()
                self.run(after)

    def held_step(self, lockstep):
        """Under the node's lock, once a goal is planned: the control step the plan made due (the
        kick's first command), or in lockstep the held tick's answer."""
        if lockstep:
            self.tick_held = False
            return self.try_step()
        if self.controller.first_command_due:
            return self.control_step(rospy.Time.now())
        return []

    def report(self, goal, events, timing):
        for e in events:
            if e.status == "rejected":
                rospy.loginfo("kick goal %s %s, answered %s: %s", goal,
                              "unreachable" if e.code == KickResult.UNREACHABLE else "rejected", timing, e.reason)
            elif e.status == "accepted" and e.same:
                rospy.logdebug("kick goal %s: the same as the running kick's, which goes on for it", goal)
            elif e.status == "accepted":
                with self.lock:
                    plan = self.controller.next_plan or self.controller.plan
                    stamp = self.last_step_stamp or rospy.Time.now()
                self.last_feedback = -1e9
                if plan is not None:
                    rolling = (" rolling (%.2f, %.2f) m/s, met at (%.3f, %.3f) m after %.2f s waiting" % (
                        (goal.ball_vx, goal.ball_vy) + tuple(plan.ball_motion.position_at(plan.t_contact))
                        + (plan.phases[0][2] - plan.phases[0][1] if plan.phases[0][0] == "wait" else 0.0,))
                        if plan.ball_motion is not None else "")
                    rospy.loginfo("kick: ball (%.3f, %.3f) m%s, %.0f deg, %.2f m/s -> %s foot, %.2f s; accepted %s",
                                  goal.ball_x, goal.ball_y, rolling, math.degrees(goal.kick_yaw), goal.kick_speed,
                                  plan.kicking_foot, plan.end_time - plan.start_time, timing)
                    self.plan_marker_pub.publish(clear_markers())
                    self.plan_marker_pub.publish(plan_markers(
                        plan, self.sole_of[plan.support], stamp, self.robot,
                        self.controller.engine.params.contact_radius))

    def on_cancel(self, gh):
        gid = gh.get_goal_id().id
        with self.lock:
            if gid in self.handles:        # a goal already answered has nothing left to cancel
                self.session.cancel(gid)
