# The stages of one goal's path through the kick node (dynamic_kick/goal_timing.py names them), once
# per goal when its path is over: a kick's at its first command and answer, a refused goal's at its
# answer. For latency breakdowns (perf_benchmark): not part of the kick's interface.
# stamps: CLOCK_MONOTONIC seconds (Python's time.monotonic), comparable between the processes of one
# machine (the planner process stamps plan_start and plan_end).
std_msgs/Header header
string goal_id
string result        # accepted, rejected, unreachable or canceled
string[] stages
float64[] stamps
