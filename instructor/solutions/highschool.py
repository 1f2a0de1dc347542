"""The four high-school assignments, in the format of ``build_assignments.ASSIGNMENTS``.

Each task is ``(name, args, doc, prose, picture, self_check)``: ``picture`` is a code cell that
draws what is asked (a matplotlib figure, before the answer cell) and ``self_check`` a code cell
after the check that plots the student's answer for them to look at (it says so and does
nothing while the function is still blank). Lengths are millimetres and angles degrees here,
as a student reads them off a drawing; the sheet drawing works in metres like the kit.
"""

SETUP_TWO_LINK = '''import matplotlib.pyplot as plt
import numpy as np
from matplotlib.transforms import Affine2D

import meiosis_lab as ml
from meiosis_lab import grading

np.set_printoptions(precision=3, suppress=True)
lengths = ml.load_model().lengths                          # the arm's lengths [m], read from its model
upper_arm = lengths["l2"] * 1000                           # shoulder to elbow [mm]
forearm = (lengths["l3"] + lengths["l4"]) * 1000           # elbow to wrist centre [mm]
shoulder_height = (lengths["lb"] + lengths["l1"]) * 1000   # shoulder axis above the table [mm]
print(f"upper arm {upper_arm:.1f} mm, forearm {forearm:.1f} mm, shoulder {shoulder_height:.1f} mm up")


def draw_arm(ax, shoulder, elbow, a, b, base=(0, 0), **style):
    """Draw a two-link arm by turning straight bars (no sin or cos here): angles in degrees."""
    upper = Affine2D().rotate_deg(shoulder).translate(*base)
    fore = Affine2D().rotate_deg_around(a, 0, elbow).rotate_deg(shoulder).translate(*base)
    (x0, y0), (x1, y1) = upper.transform([[0, 0], [a, 0]])
    x2, y2 = fore.transform([[a + b, 0]])[0]
    ax.plot([x0, x1, x2], [y0, y1, y2], "-o", lw=4, ms=8, **style)
    ax.set_aspect("equal")
    return ax'''

SETUP_POSE = '''import matplotlib.pyplot as plt
import numpy as np

import meiosis_lab as ml
from meiosis_lab import grading

np.set_printoptions(precision=3, suppress=True)
home = ml.load_model().home                                # the arm's home angles [rad]


def draw_pose(ax, v, label):
    """Draw the arm (side view: reach and height) holding pose vector v [mm, deg], via the kit's IK."""
    R = ml.rpy_to_matrix(*np.radians(v[3:6]))
    q = ml.ik_nearest(np.asarray(v[:3]) / 1000, R, home)
    points, frames = ml.fk_frames(q)
    points = np.vstack([[0, 0, 0], points]) * 1000
    reach = np.hypot(points[:, 0], points[:, 1])
    ax.plot(reach, points[:, 2], "-o", lw=3, label=label)
    y_axis = frames[-1][:, 1] * 60                          # the approach axis, 60 mm long
    radial = points[-1, :2] / max(np.hypot(*points[-1, :2]), 1e-9)
    ax.annotate("", xy=(reach[-1] + y_axis[:2] @ radial, points[-1, 2] + y_axis[2]),
                xytext=(reach[-1], points[-1, 2]), arrowprops=dict(arrowstyle="->", lw=2))
    ax.set_xlabel("reach from the base [mm]")
    ax.set_ylabel("height [mm]")
    ax.set_aspect("equal")
    return ax'''

SETUP_DRAW = '''import matplotlib.pyplot as plt
import numpy as np

import meiosis_lab as ml
from meiosis_lab import grading
from meiosis_lab.marker import write_sim
from meiosis_lab.marker.writing import Sheet

np.set_printoptions(precision=4, suppress=True)
sheet = Sheet.from_model()       # the paper: sheet.centre (3,) and sheet.size (2,) [m]
print(f"the sheet is {sheet.size[0] * 1000:.0f} mm x {sheet.size[1] * 1000:.0f} mm, centred at "
      f"({sheet.centre[0] * 1000:.0f}, {sheet.centre[1] * 1000:.0f}) mm")


def show_sheet(ax):
    """The sheet seen from above, in millimetres."""
    (cx, cy), (w, h) = sheet.centre[:2] * 1000, sheet.size * 1000
    ax.add_patch(plt.Rectangle((cx - w / 2, cy - h / 2), w, h, color="0.93"))
    ax.set_xlim(cx - w / 2 - 10, cx + w / 2 + 10)
    ax.set_ylim(cy - h / 2 - 10, cy + h / 2 + 10)
    ax.set_aspect("equal")
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    return ax


def draw_with_the_arm(line):
    """Draw the polyline (n, 2) [m] with the simulated arm, as the check does, and plot the ink
    (it takes a few seconds)."""
    result = grading.drawing.ink_of(line)
    ax = write_sim.plot_ink(result, show_sheet(plt.subplots(figsize=(6, 4.5))[1]))
    plt.show()
    return result'''

PICTURE_HAND = '''fig, ax = plt.subplots(figsize=(5, 4))
draw_arm(ax, 35, 60, 200, 150, color="tab:blue")
ax.annotate("shoulder angle s\\n(from the x axis)", (60, 15))
ax.annotate("elbow angle e\\n(from the upper arm)", (175, 130))
ax.annotate("a", (70, 65), fontsize=14)
ax.annotate("b", (180, 230), fontsize=14)
ax.annotate("hand = ?", (120, 290), fontsize=12, color="tab:red")
ax.axhline(0, color="0.7", lw=1)
ax.set_xlim(-20, 330)
ax.set_ylim(-30, 330)
ax.set_title("What is asked: where is the hand?")
plt.show()'''

SELF_CHECK_HAND = '''# Self-check: your elbow (red x) and hand (red +) should sit on the joints of the drawn arm.
try:
    fig, ax = plt.subplots(figsize=(5, 4))
    for s, e, a, b in [(35, 60, 200, 150), (120, -45, 150, 120), (-30, 100, 180, 90)]:
        draw_arm(ax, s, e, a, b, alpha=0.5)
        ex, ey = elbow_point(s, a)
        hx, hy = hand_point(s, e, a, b)
        ax.plot(ex, ey, "rx", ms=12, mew=3)
        ax.plot(hx, hy, "r+", ms=16, mew=3)
    ax.set_title("Self-check: red marks on the joints?")
    plt.show()
except NotImplementedError as error:
    print("write elbow_point and hand_point first:", error)'''

PICTURE_WRIST = '''fig, ax = plt.subplots(figsize=(6, 4))
ax.add_patch(plt.Rectangle((-80, -20), 160, 20, color="0.8"))
ax.plot([0, 0], [0, shoulder_height], "k-", lw=6)
draw_arm(ax, 45, -90, upper_arm, forearm, base=(0, shoulder_height), color="tab:blue")
ax.annotate(f"shoulder, {shoulder_height:.1f} mm above the table", (10, shoulder_height - 30))
ax.annotate("q2", (40, shoulder_height + 20), fontsize=12)
ax.annotate("q3 (negative: the elbow bends down)", (200, shoulder_height + 200))
ax.annotate("wrist centre = (reach, height) ?", (330, shoulder_height - 60), color="tab:red")
ax.set_xlim(-100, 650)
ax.set_ylim(-30, 500)
ax.set_xlabel("reach along +y [mm]")
ax.set_ylabel("height above the table [mm]")
ax.set_title("What is asked: the MEIOSIS arm from the side (joint 1 at 0)")
plt.show()'''

SELF_CHECK_WRIST = '''# Self-check: your wrist centre (red +) should sit at the end of the drawn MEIOSIS arm.
try:
    fig, ax = plt.subplots(figsize=(6, 4))
    for q2, q3 in [(45, -90), (100, -60), (20, -140)]:
        draw_arm(ax, q2, q3, upper_arm, forearm, base=(0, shoulder_height), alpha=0.5)
        reach, height = wrist_in_plane(q2, q3)
        ax.plot(reach, height, "r+", ms=16, mew=3)
    ax.axhline(0, color="0.5")
    ax.set_title("Self-check: red marks at the wrist?")
    plt.show()
except NotImplementedError as error:
    print("write wrist_in_plane first:", error)'''

PICTURE_RING = '''fig, ax = plt.subplots(figsize=(5, 5))
a, b = 200, 120
for s in range(0, 360, 30):
    draw_arm(ax, s, 0, a, b, color="tab:blue", alpha=0.3)
    draw_arm(ax, s, 180, a, b, color="tab:orange", alpha=0.3)
ax.set_title("What is asked: the closest and farthest the hand gets\\n(blue: stretched, orange: folded)")
plt.show()'''

PICTURE_IK = '''fig, ax = plt.subplots(figsize=(5, 4))
x, y, a, b = 300, 200, 250, 280
ax.plot(x, y, "r*", ms=18)
ax.annotate("target (x, y)", (x + 10, y + 10), color="tab:red")
ax.add_patch(plt.Circle((0, 0), a + b, fill=False, ls="--", color="0.6"))
ax.set_xlim(-100, 600)
ax.set_ylim(-300, 550)
ax.set_aspect("equal")
ax.set_title("What is asked: which shoulder and elbow angles put the hand on the star?\\n"
             "(there are two answers: elbow up and elbow down)")
plt.show()'''

SELF_CHECK_IK = '''# Self-check: both of your arms (blue and orange) should end on the star.
try:
    fig, ax = plt.subplots(figsize=(5, 4))
    x, y, a, b = 300, 200, 250, 280
    for (s, e), colour in zip(two_link_ik(x, y, a, b), ["tab:blue", "tab:orange"]):
        draw_arm(ax, s, e, a, b, color=colour, label=f"s = {s:.1f} deg, e = {e:.1f} deg")
    ax.plot(x, y, "r*", ms=18)
    ax.legend()
    ax.set_title("Self-check: two arms, both on the star?")
    plt.show()
except NotImplementedError as error:
    print("write two_link_ik first:", error)'''

SELF_CHECK_KIT = '''# Self-check: your (q2, q3) drawn on the MEIOSIS arm should reach the star.
try:
    fig, ax = plt.subplots(figsize=(6, 4))
    for reach, height in [(400, 300), (250, 100), (150, 450)]:
        q2, q3 = shoulder_elbow(reach, height)
        draw_arm(ax, q2, q3, upper_arm, forearm, base=(0, shoulder_height), alpha=0.6)
        ax.plot(reach, height, "r*", ms=14)
    ax.axhline(0, color="0.5")
    ax.set_title("Self-check: every arm on its star?")
    plt.show()
except NotImplementedError as error:
    print("write shoulder_elbow first:", error)'''

PICTURE_POSE = '''fig, ax = plt.subplots(figsize=(7, 1.6))
ax.axis("off")
names = ["x", "y", "z", "roll", "pitch", "yaw"]
units = ["mm", "mm", "mm", "deg", "deg", "deg"]
for k, (name, unit, value) in enumerate(zip(names, units, [0, 300, 100, -90, 0, 0])):
    ax.add_patch(plt.Rectangle((k, 0), 0.95, 1, color="tab:blue" if k < 3 else "tab:orange", alpha=0.3))
    ax.text(k + 0.47, 0.62, f"{value}", ha="center", fontsize=14)
    ax.text(k + 0.47, 0.2, f"{name} [{unit}]", ha="center")
ax.set_xlim(0, 6)
ax.set_title("What is asked: a pose vector, where the tool point is (blue) and which way it points (orange)")
plt.show()'''

SELF_CHECK_DOWN = '''# Self-check: the arm at your poses, seen from the side; the arrow (the approach axis) should point down.
try:
    fig, ax = plt.subplots(figsize=(6, 4))
    for x, y, z in [(0, 300, 100), (150, 250, 60), (-200, 200, 150)]:
        v = pose_down_at(x, y, z)
        draw_pose(ax, v, f"({x}, {y}, {z}) mm")
        print(f"({x}, {y}, {z}) mm:", ml.orientation_words(ml.rpy_to_matrix(*np.radians(v[3:])), at=v[:3]))
    ax.legend()
    plt.show()
except NotImplementedError as error:
    print("write pose_down_at first:", error)'''

SELF_CHECK_POSE_OF = '''# Self-check: the arm drawn from your pose vector should look like the arm at those joint angles.
try:
    q = np.array([20, 60, -100, 0, -50, 0])
    v = pose_of(q)
    print("your pose vector:", np.round(v, 1))
    fig, ax = plt.subplots(figsize=(6, 4))
    points = np.vstack([[0, 0, 0], ml.fk_frames(np.radians(q))[0]]) * 1000
    ax.plot(np.hypot(points[:, 0], points[:, 1]), points[:, 2], "k--", lw=6, alpha=0.3, label="the arm at q")
    draw_pose(ax, v, "the arm at your pose vector")
    ax.legend()
    plt.show()
except NotImplementedError as error:
    print("write pose_of first:", error)'''

PICTURE_SQUARE = '''fig, ax = plt.subplots(figsize=(6, 4.5))
show_sheet(ax)
cx, cy, side = 30, 320, 50
ax.plot([cx - side / 2, cx + side / 2, cx + side / 2, cx - side / 2, cx - side / 2],
        [cy - side / 2, cy - side / 2, cy + side / 2, cy + side / 2, cy - side / 2], "--", color="tab:red")
ax.plot(cx, cy, "k+", ms=12)
ax.annotate("centre", (cx + 2, cy + 2))
ax.annotate("side", (cx - 6, cy - side / 2 - 9))
ax.set_title("What is asked: a square's pen path (5 corners, the last = the first)")
plt.show()'''

SELF_CHECK_SQUARE = '''# Self-check: the simulated arm draws your square; the blue ink should lie on the grey target.
try:
    line = square(sheet.centre[:2] + [0.03, 0.02], 0.05)
    draw_with_the_arm(line)
except NotImplementedError as error:
    print("write square first:", error)'''

PICTURE_CIRCLE = '''fig, ax = plt.subplots(figsize=(6, 4.5))
show_sheet(ax)
t = np.radians(40)
cx, cy, r = -20, 300, 30
ax.add_patch(plt.Circle((cx, cy), r, fill=False, ls="--", color="tab:red"))
ax.plot([cx, cx + r * np.cos(t)], [cy, cy + r * np.sin(t)], "k-")
ax.annotate("r", (cx + 10, cy + 12))
ax.annotate("angle t", (cx + 6, cy + 2))
ax.plot(cx, cy, "k+", ms=12)
ax.set_title("What is asked: points all round a circle, from t = 0 to a full turn")
plt.show()'''

SELF_CHECK_CIRCLE = '''# Self-check: the simulated arm draws your circle; the blue ink should lie on the grey target.
try:
    line = circle(sheet.centre[:2] + [-0.02, 0.0], 0.03)
    draw_with_the_arm(line)
except NotImplementedError as error:
    print("write circle first:", error)'''

HIGH_SCHOOL = {
    "two_link_fk": ("Assignment HS1 — A two-link arm: where is the hand?", "lab 01a", SETUP_TWO_LINK,
                    "the arm's shoulder and elbow as a two-link arm (report 5.2, in its vertical plane)", [
        ("elbow_point", "shoulder, a", "Elbow point [x, y] [mm] of an upper arm of length a [mm] at `shoulder` degrees from the x axis.",
         "## 1. The elbow\n\nThe upper arm starts at the shoulder (0, 0) and is `a` mm long, turned `shoulder` degrees up from the x axis. On the unit circle the point at angle θ is (cos θ, sin θ); the elbow is `a` times that. `np.cos` wants radians: `np.radians(shoulder)`.",
         PICTURE_HAND, None),
        ("hand_point", "shoulder, elbow, a, b", "Hand point [x, y] [mm]: the forearm of length b [mm] turned `elbow` degrees from the upper arm.",
         "## 2. The hand\n\nThe elbow angle is measured from the upper arm, so the forearm points at `shoulder + elbow` degrees from the x axis. Start at the elbow and add the forearm: $x = a\\cos s + b\\cos(s + e)$, $y = a\\sin s + b\\sin(s + e)$.",
         None, SELF_CHECK_HAND),
        ("wrist_in_plane", "q2, q3", "The MEIOSIS wrist centre [reach, height] [mm] for the kit's angles q2, q3 [deg], joint 1 at 0. Use upper_arm, forearm and shoulder_height.",
         "## 3. The MEIOSIS arm is a two-link arm\n\nSeen from the side, the MEIOSIS shoulder (joint 2) and elbow (joint 3) are exactly this two-link arm: `q2` is the shoulder angle, `q3` the elbow angle (negative: the elbow bends down), `upper_arm` and `forearm` the lengths. The shoulder sits `shoulder_height` above the table, so add that to the height.",
         PICTURE_WRIST, SELF_CHECK_WRIST),
        ("reach_ring", "a, b", "The closest and farthest the hand gets from the shoulder, [inner, outer] [mm].",
         "## 4. The reachable ring\n\nTurning both joints all the way round, the hand sweeps a ring. Stretched straight it is farthest away; folded back it is closest.",
         PICTURE_RING, None),
    ]),
    "two_link_ik": ("Assignment HS2 — A two-link arm: reaching a point", "lab 03a", SETUP_TWO_LINK,
                    "the inverse position of section 5.4 for the shoulder and elbow", [
        ("can_reach", "x, y, a, b", "True if the hand of a two-link arm (links a, b [mm]) can reach the point (x, y) [mm], else False.",
         "## 1. In reach or not?\n\nThe hand reaches every distance from the shoulder between |a − b| and a + b (the ring of assignment HS1). The distance of (x, y) is $\\sqrt{x^2 + y^2}$ (`np.hypot(x, y)`).",
         PICTURE_IK, None),
        ("two_link_ik", "x, y, a, b", "Both answers [[s1, e1], [s2, e2]] [deg] that put the hand at (x, y) [mm]: elbow angles of opposite sign.",
         "## 2. Both answers\n\nThe law of cosines, $c^2 = a^2 + b^2 - 2ab\\cos C$, with $c^2 = x^2 + y^2$ and $C$ the angle *inside* the elbow. Our elbow angle $e$ is the *bend* away from straight: $C = 180° - e$, and $\\cos(180° - e) = -\\cos e$, so the sign flips: $x^2 + y^2 = a^2 + b^2 + 2ab\\cos e$. That gives $\\cos e$, and two elbows, $+e$ and $-e$. For each, the shoulder is the direction to the point minus the angle the forearm adds: $s = \\operatorname{atan2}(y, x) - \\operatorname{atan2}(b\\sin e,\\ a + b\\cos e)$. `np.arctan2` works in all four quadrants.",
         None, SELF_CHECK_IK),
        ("shoulder_elbow", "reach, height", "The kit's [q2, q3] [deg] that put the MEIOSIS wrist centre at (reach, height) [mm] with q3 < 0.",
         "## 3. The MEIOSIS shoulder and elbow\n\nThe MEIOSIS elbow only bends one way: q3 is always negative (its limits are about −150.6° to −19.3°). Measure the point from the shoulder, `shoulder_height` above the table, and keep the answer with the negative elbow.",
         None, SELF_CHECK_KIT),
    ]),
    "pose_vectors": ("Assignment HS3 — Reading and writing pose vectors", "labs 00 and 03a", SETUP_POSE,
                     "the pose vector of 4.4.2.a", [
        ("split_pose", "v", "From the pose vector v = [x, y, z, roll, pitch, yaw] (mm, deg): return p (3,) [m] and the angles (3,) [rad].",
         "## 1. Reading a pose vector\n\nThe pose vector holds what people type: millimetres and degrees. The kit's functions want metres and radians. Split it in two and convert each half.",
         PICTURE_POSE, None),
        ("pose_down_at", "x, y, z", "The pose vector [mm, deg] that holds the gripper straight down at the point (x, y, z) [mm], its jaws turned with the arm.",
         "## 2. Writing a pose: pointing down\n\nThe gripper's approach axis is the tool's y axis. At roll = pitch = yaw = 0 it points straight ahead (+y); roll = −90° turns it to point straight down at the table. Then yaw turns it about the vertical, as joint 1 turns the arm toward the point: yaw = atan2(−x, y), in degrees.",
         None, SELF_CHECK_DOWN),
        ("pose_of", "q", "The pose vector [mm, deg] of the arm at joint angles q (6,) [deg]. Use ml.fk and ml.matrix_to_rpy (not ml.pose_to_vector).",
         "## 3. Writing a pose: where the arm is\n\n`ml.fk(q)` takes radians and gives the tool point p in metres and the rotation R. `ml.matrix_to_rpy(R)` gives roll, pitch, yaw in radians. Convert both to the pose vector's units and join them with `np.concatenate`.",
         None, SELF_CHECK_POSE_OF),
    ]),
    "draw_a_shape": ("Assignment HS4 — Draw a shape", "labs 11 and 13a", SETUP_DRAW,
                     "drawing with the marker, requirement 4.3.8", [
        ("square", "centre, side", "The pen path of a square: its 5 corners (5, 2) [m], the last equal to the first, sides along x and y.",
         "## 1. A square\n\nThe marker follows the points you give, in order, pen down. A closed square needs its first corner again at the end. Each corner is half a side from the centre along x and along y. The check draws your square with the simulated arm and judges the *ink*: where its middle is, how big it is, and whether it follows the square (a point each).",
         PICTURE_SQUARE, SELF_CHECK_SQUARE),
        ("circle", "centre, radius", "The pen path of a circle: points (n, 2) [m] all round it, n >= 30, the last equal to the first.",
         "## 2. A circle\n\nA point on a circle of radius r around (cx, cy) at the angle t is $(c_x + r\\cos t,\\ c_y + r\\sin t)$. Let t run from 0 to a full turn, $2\\pi$ radians, in small steps (`np.linspace`).",
         PICTURE_CIRCLE, SELF_CHECK_CIRCLE),
    ]),
}

RULES_PARTIAL = """**Partial credit.** When part of your answer is right (x but not y, one of two answers, a shape
of the right size in the wrong place), the check gives you part of the points, says which part is
wrong and gives a hint. The pictures are drawn by the cells: run them. The *self-check* cells plot
your answer next to what it should look like."""
