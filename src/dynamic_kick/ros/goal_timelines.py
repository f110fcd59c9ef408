"""The kick node's goal timelines (a mixin of scripts/kick_node's KickNode, beside GoalHandling): each
goal's stages stamped as it goes (dynamic_kick.goal_timing), published once on kick/goal_timing
(a diagnostic_msgs/DiagnosticArray, one status: the goal, its result, each stage's stamp) when its path is over, for latency breakdowns (perf_benchmark). A few
time.monotonic() calls per goal; nothing waits on them.

Uses the node's `lock`, `timelines` (goal id -> GoalTimeline, made in on_goal) and `timing_pub`, and
GoalHandling's `tell`."""
from dynamic_kick.kick_session import UNREACHABLE
import rospy
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue

MAX_TIMELINES = 50     # goals whose path never ended (a kick that never stepped) are forgotten


class GoalTimelines:
    def mark(self, goal_id, stage, t=None):
        with self.lock:
            timeline = self.timelines.get(goal_id)
            if timeline is not None:
                timeline.mark(stage, t)

    def mark_plan(self, goal_id, planned):
        """The planning's own start and end where it ran (a Prepared, or the refusal's exception), then
        its return here; and its CPU time and wait for a core there."""
        stamps = getattr(planned, "stamps", None) or ()
        if len(stamps) == 2:
            self.mark(goal_id, "plan_start", stamps[0])
            self.mark(goal_id, "plan_end", stamps[1])
        self.mark(goal_id, "prepared")
        planning = getattr(planned, "planning", None)      # (wall, CPU, wait or None) s where it ran
        if planning and len(planning) >= 2:
            with self.lock:
                timeline = self.timelines.get(goal_id)
                if timeline is not None:
                    timeline.plan_cpu = planning[1]
                    timeline.plan_wait = planning[2] if len(planning) > 2 else None

    def answer(self, events):
        """Goal events of the goal path -> actionlib (outside the node's lock), stamped."""
        self.tell(events)
        with self.lock:
            for e in events:
                timeline = self.timelines.get(e.goal_id)
                if timeline is None or timeline.has("answered"):
                    continue
                timeline.mark("answered")
                timeline.result = (e.status if e.status != "rejected" else
                                   "unreachable" if e.code == UNREACHABLE else "rejected")

    def close_timeline(self, goal_id):
        """The goal thread is done with the goal: its timeline goes out once its path is over."""
        with self.lock:
            timeline = self.timelines.get(goal_id)
            if timeline is not None:
                timeline.closed = True
        self.publish_timeline(goal_id)

    def publish_timeline(self, goal_id):
        with self.lock:
            timeline = self.timelines.get(goal_id)
            if timeline is None or not timeline.complete:
                return
            del self.timelines[goal_id]
        status = DiagnosticStatus(level=DiagnosticStatus.OK, name="kick goal timing",
                                  hardware_id=goal_id, message=timeline.result,
                                  values=[KeyValue(k, v) for k, v in timeline.key_values()])
        msg = DiagnosticArray(status=[status])
        msg.header.stamp = rospy.Time.now()
        self.timing_pub.publish(msg)
