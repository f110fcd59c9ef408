"""The reach benchmark's heat map (scripts/reach_benchmark --plot): for each kick direction, the region's
ball places seen from above, each coloured by the share of its speeds that plan, and where goals are
refused, a letter for what stops them most often (the UNREACHABLE reasons, each foot's closest miss).
Plain Python; matplotlib only when drawing."""
import collections
import math
import re

# what an UNREACHABLE reason's part (one foot's closest miss) names, first match wins
LIMITS = (("S", "the leg's span", r"would have to reach"),
          ("C", "the legs' collision", r"would collide"),
          ("G", "the ground", r"of the ground"),
          ("B", "the ball", r"touch the ball"),
          ("T", "the legs' torque", r"torque"),
          ("V", "the servos' speed", r"servos|fall behind|catch up"),
          ("L", "room at a joint limit", r"of its limit"),
          ("M", "the CoM's margin over the support foot", r"centre of mass would come"),
          ("I", "IK: out of reach or a joint limit", r"cannot reach|outside joint limits|out of reach"))


def limit_of(reason: str) -> str:
    """The letter of LIMITS for one foot's part of an UNREACHABLE reason ("?" when none matches)."""
    for letter, _name, pattern in LIMITS:
        if re.search(pattern, reason):
            return letter
    return "?"


def foot_parts(reason: str):
    """'left foot: ...; right foot: ...' -> the parts."""
    return [p.strip() for p in re.split(r";\s*(?=(?:left|right) foot:)", reason) if p.strip()]


def limit_counts(rows):
    """Counter of LIMITS letters over every UNREACHABLE goal's foot reasons (each foot's closest miss)."""
    return collections.Counter(limit_of(p) for r in rows if r["status"] == "unreachable"
                               for p in foot_parts(r["reason"]))


def cells(rows):
    """{direction deg: {(x, y): (planned, goals, Counter of limit letters)}} over the goals that were not
    rejected (a ball overlapping a foot). rows: reach_benchmark --json's [{goal, status, reason}]."""
    out = collections.defaultdict(dict)
    for r in rows:
        if r["status"] == "rejected":
            continue
        g = r["goal"]
        key = (round(g["ball_x"], 4), round(g["ball_y"], 4))
        d = int(round(math.degrees(g["kick_yaw"])))
        planned, total, limits = out[d].get(key, (0, 0, collections.Counter()))
        if r["status"] == "unreachable":
            limits.update(limit_of(p) for p in foot_parts(r["reason"]))
        out[d][key] = (planned + (r["status"] == "planned"), total + 1, limits)
    return dict(out)


def draw(rows, path, title=""):
    """The heat map of reach_benchmark's outcomes (rows as in cells()) to a PNG at path."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    by_dir = cells(rows)
    directions = sorted(by_dir)
    cols = min(7, len(directions))
    nrows = int(math.ceil(len(directions) / cols))
    fig, axes = plt.subplots(nrows, cols, figsize=(2.1 * cols, 2.5 * nrows + 0.7), squeeze=False)
    cmap = matplotlib.colormaps["RdYlGn"]
    for ax in axes.flat:
        ax.axis("off")
    for ax, d in zip(axes.flat, directions):
        ax.axis("on")
        xs = sorted({x for x, _ in by_dir[d]})
        ys = sorted({y for _, y in by_dir[d]}, reverse=True)      # seen from above: the robot's left on the left
        for (x, y), (planned, total, limits) in by_dir[d].items():
            i, j = ys.index(y), xs.index(x)
            ax.add_patch(plt.Rectangle((i - 0.5, j - 0.5), 1, 1, color=cmap(planned / total)))
            if limits:
                ax.text(i, j, limits.most_common(1)[0][0], ha="center", va="center", fontsize=8)
        ax.set_xlim(-0.5, len(ys) - 0.5)
        ax.set_ylim(-0.5, len(xs) - 0.5)
        ax.set_xticks(range(len(ys)), ["%.0f" % (100 * y) for y in ys], fontsize=6)
        ax.set_yticks(range(len(xs)), ["%.0f" % (100 * x) for x in xs], fontsize=6)
        ax.set_title("%+d°" % d, fontsize=9, pad=16)
        # the kick direction (yaw from the robot's x axis, ahead up and left to the left)
        ax.annotate("", xy=(len(ys) / 2 - 0.5 - 0.9 * math.sin(math.radians(d)), len(xs) - 0.6 + 0.9 * math.cos(math.radians(d))),
                    xytext=(len(ys) / 2 - 0.5, len(xs) - 0.6), annotation_clip=False,
                    arrowprops=dict(arrowstyle="->", color="k", lw=1.2))
    legend = ", ".join("%s %s" % (letter, name) for letter, name, _ in LIMITS)
    fig.suptitle((title + "\n" if title else "") + "ball x ahead (cm, up) by y aside (cm, left to the left); "
                 "colour: share of the speeds planned (green all, red none)\nletter: what stops the refused "
                 "goals most often: " + legend, fontsize=8)
    fig.tight_layout(rect=(0, 0, 1, 0.9))
    fig.savefig(path, dpi=110)
    plt.close(fig)
