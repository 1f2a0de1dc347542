"""Write assignments/*.ipynb from the tasks below (run: python instructor/solutions/build_assignments.py).

Each assignment: a title and the rules, a setup cell, then per graded function the task in prose,
a blank answer cell (tag ``answer``, fixed function name, raises ``NotImplementedError``) and a
check cell (tag ``check``, ``# NBVAL_CHECK_OUTPUT``) whose stored output is the PASS verdict.
The high-school assignments (``highschool.py``) add a picture cell of what is asked before the
answer and a self-check plot after the check, and their checks give partial credit.
"""

import pathlib
import sys

import nbformat

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))
from meiosis_lab.grading import CHECKS, verdict_pass  # noqa: E402
from instructor.solutions.highschool import HIGH_SCHOOL, RULES_PARTIAL  # noqa: E402

RULES = """**How this assignment is graded.** Write each function in its *answer* cell, under the fixed
name it already has, and run the *check* cell below it. The check tries your function at random
inputs against the kit's own answer and prints `PASS` or the first input where yours differs. When
your instructor grades, only your answer cells are taken (edited check cells do not count), the
random inputs are new ones you have not seen, and every cell has a time limit. Do not print the
verdict yourself: it earns nothing. Run *Kernel → Restart & Run All* before you hand in."""

SETUP_ROT = "import numpy as np\n\nfrom meiosis_lab import grading\n\nnp.set_printoptions(precision=4, suppress=True)"
SETUP_KIN = """import itertools

import numpy as np

import meiosis_lab as ml
from meiosis_lab import grading

np.set_printoptions(precision=4, suppress=True)
model = ml.load_model()
L = model.lengths            # metres: lb, l1, l2, l3, l4, l5
lo, hi = model.limits.T      # joint limits [rad]"""

SETUP_EOM = """import numpy as np

import meiosis_lab as ml
from meiosis_lab import grading
from meiosis_lab.dynamics import dynamics_for

np.set_printoptions(precision=4, suppress=True)
model = ml.load_model()
dyn = dynamics_for(model)    # the kit's equations; use dyn.H(q) only where a task says so
n = dyn.numbers              # every number of the model, by name
g = n["g"]                   # [m/s^2], gravity along -z


def inertia_of(i):
    # inertia (3, 3) of link i about its centre of mass, in the link's frame [kg m^2]
    xx, yy, zz, xy, xz, yz = (n[f"I{k}{i}"] for k in ("xx", "yy", "zz", "xy", "xz", "yz"))
    return np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]])


# index 0 is link 1, ..., index 5 is link 6 (the gripper and fingers included)
mass = np.array([n[f"m{i}"] for i in range(1, 7)])                      # [kg]
com = np.array([[n[f"c{a}{i}"] for a in "xyz"] for i in range(1, 7)])   # centres of mass, link frames [m]
inertia = np.array([inertia_of(i) for i in range(1, 7)])                # about the centres of mass [kg m^2]
armature = np.array([n[f"a{i}"] for i in range(1, 7)])                  # servo rotors seen at the joints [kg m^2]
lo, hi = model.limits.T      # joint limits [rad]"""
SETUP_SERVO = """import numpy as np

from meiosis_lab import grading, servo

np.set_printoptions(precision=4, suppress=True)
t = np.linspace(0, 0.6, 300)                         # a step to try your functions on [s]
position = servo.step_response(t, zeta=0.4, wn=25.0, start=0.2, final=1.0)   # [rad]"""
SETUP_WRITE = """import numpy as np

import meiosis_lab as ml
from meiosis_lab import grading
from meiosis_lab.marker.writing import Sheet, text_strokes

np.set_printoptions(precision=4, suppress=True)
model = ml.load_model()
sheet = Sheet.from_model()       # the paper: sheet.centre (3,) and sheet.size (2,) [m]
tip_offset = model.marker_tip    # the marker tip in the tool frame [m], along the tool's y axis"""

ASSIGNMENTS = {
    "rotations": ("Assignment 1 — Rotations", "lab 01", SETUP_ROT, "rotations of section 5.2 and the pose vector of 4.4.2.a", [
        ("rotx", "angle", "Rotation matrix (3, 3) about x by `angle` [rad]. Write the entries yourself with `np.cos` and `np.sin` (not `ml.rotx`).",
         "## 1. The elementary rotations\n\n$R_x(\\theta)$ keeps the x axis and turns the y-z plane by θ (lab 01, section 1)."),
        ("roty", "angle", "Rotation matrix (3, 3) about y by `angle` [rad].",
         "Now y. Careful with the signs: the report prints this one wrongly (lab 01, section 2)."),
        ("rotz", "angle", "Rotation matrix (3, 3) about z by `angle` [rad].", "And z, the axis of joint 1."),
        ("rpy_to_matrix", "roll, pitch, yaw", "R = Rz(yaw) @ Ry(pitch) @ Rx(roll); angles [rad]. Use your functions above.",
         "## 2. Roll, pitch and yaw\n\nThe pose vector's orientation (report 4.4.2.a) is fixed-axis roll-pitch-yaw:\n$R = R_z(\\text{yaw})\\,R_y(\\text{pitch})\\,R_x(\\text{roll})$."),
        ("matrix_to_rpy", "R", "Angles [roll, pitch, yaw] [rad] of rotation R (3, 3); pitch is in (-90, 90) deg here.",
         "Back from the matrix: $\\text{pitch} = \\operatorname{atan2}(-r_{31}, \\sqrt{r_{11}^2 + r_{21}^2})$, $\\text{roll} = \\operatorname{atan2}(r_{32}, r_{33})$, $\\text{yaw} = \\operatorname{atan2}(r_{21}, r_{11})$."),
        ("eigen_angle", "R_a, R_b", "Angle [rad] in [0, pi] of the rotation R_a^T R_b that takes R_a to R_b.",
         "## 3. The eigen angle\n\nThe accuracy requirements (4.3.3, 4.3.4) measure orientation error as the angle α of $R_a^T R_b$: $\\operatorname{tr} R = 1 + 2\\cos\\alpha$. Mind rounding: the cosine you compute can come out a hair above 1."),
    ]),
    "forward_kinematics": ("Assignment 2 — Forward kinematics", "lab 02", SETUP_KIN, "the chain of section 5.2 and the lengths of 4.3.5.a", [
        ("tool_orientation", "q", "Rotation T6 (3, 3) of the gripper for joint angles q (6,) [rad]. You may use ml.rotx, ml.roty, ml.rotz.",
         "## 1. Orientation\n\n$T_6 = R_z(q_1) R_x(q_2) R_x(q_3) R_y(q_4) R_x(q_5) R_y(q_6)$ (lab 02, section 1)."),
        ("wrist_centre", "q", "Wrist centre r5 (3,) [m] in the base frame. Lengths are in L (metres).",
         "## 2. The wrist centre\n\n$r_5 = r_2 + T_2 [0, \\ell_2, 0]^T + T_3 [0, \\ell_3 + \\ell_4, 0]^T$ with $r_2 = [0, 0, \\ell_b + \\ell_1]^T$."),
        ("fk", "q", "Tool point p (3,) [m] and rotation R (3, 3): return p, R.",
         "## 3. The tool point\n\n$r_6 = r_5 + T_6 [0, \\ell_5, 0]^T$. At q = 0 it is (0, 582.5, 220.8) mm."),
    ]),
    "inverse_kinematics": ("Assignment 3 — Inverse kinematics", "lab 03", SETUP_KIN, "the closed-form inverse of section 5.4, with its slips corrected", [
        ("wrist_centre_of", "p, R", "Wrist centre p_c (3,) [m] of target tool point p [m] and rotation R.",
         "## 1. Decoupling\n\n$p_c = p - \\ell_5 R[:, 2]$ (the second column, index 1 in numpy)."),
        ("ik", "p, R", "Every solution inside the joint limits, an array (k, 6) [rad], k >= 0 (no duplicates).",
         "## 2. All the solutions\n\nEight branches $(\\sigma_1, \\sigma_3, \\sigma_5)$ (lab 03, sections 2-4); wrap each angle into its limits with `lo + np.mod(q - lo, 2 * np.pi)` and keep those inside."),
        ("ik_nearest", "p, R, q_ref", "The solution (6,) [rad] closest to q_ref (Euclidean distance in joint space).",
         "## 3. The nearest solution\n\nA robot moving from its current angles wants the closest solution."),
    ]),
    "jacobian": ("Assignment 4 — The Jacobian", "lab 04", SETUP_KIN, "the velocity kinematics of section 5.3", [
        ("jacobian", "q", "Geometric Jacobian (6, 6) at the tool point, rows [v; w] in the base frame. ml.fk_frames(q) gives r1..r6 and T1..T6.",
         "## 1. The geometric Jacobian\n\nColumn $i$ is $[a_i \\times (r_6 - o_i);\\ a_i]$ (lab 04, section 1)."),
        ("joint_rates", "q, twist", "Joint rates qd (6,) [rad/s] that give the tool twist [v; w] [m/s, rad/s].",
         "## 2. Resolved rate\n\n$\\dot q = J(q)^{-1} [v; \\omega]$. Solve, do not invert."),
        ("manipulability", "q", "Yoshikawa's manipulability |det J| [m^3].",
         "## 3. Manipulability\n\nZero on the singular sets (lab 04, section 3)."),
    ]),
    "equations_of_motion": ("Assignment 5 — Equations of motion", "lab 05", SETUP_EOM, "the gravity, mass-matrix and static-torque terms of eq. 1 in section 5.5", [
        ("potential_energy", "q", "Potential energy U (a number) [J] of the six links at joint angles q (6,) [rad]. ml.fk_frames(q) gives r1..r6 and T1..T6.",
         "## 1. Potential energy\n\nLink $i$'s centre of mass is at $r_{B,i} + T_i c_i$ in the base frame: its frame's origin plus its centre-of-mass offset `com[i]` turned by $T_i$. Links 1-5 have their origins at $r_1 \\dots r_5$; link 6 turns about the wrist centre, so its origin is $r_5$ too (`r[min(i, 4)]`). Then $U = \\sum_i m_i\\, g\\, z_{c,i}$ (lab 05, section 6)."),
        ("gravity_torque", "q", "Gravity torques G (6,) [N m]: G_j = dU/dq_j. Central differences of your potential_energy with a step h = 1e-6 rad are accurate enough.",
         "## 2. Gravity torques\n\n$G = \\partial U / \\partial q$. Nudge one joint at a time: $G_j \\approx \\dfrac{U(q + h e_j) - U(q - h e_j)}{2h}$."),
        ("wrist_inertia", "q", "H[4, 4] (joint 5, the wrist pitch) of the mass matrix [kg m^2], from mass, com, inertia and armature. Write it yourself (not dyn.H).",
         "## 3. One entry of the mass matrix\n\nJoint 5 turns links 5 and 6 about its $x$ axis. With $J = I - m\\,S(c)^2$ each link's inertia about its origin (the wrist centre) and $S(c)$ the skew matrix of lab 01,\n$H_{55} = a_5 + J^{(5)}_{xx} + \\left(R_y(q_6)\\,J^{(6)}\\,R_y(q_6)^T\\right)_{xx}$ (lab 05, section 4; index 4 in numpy)."),
        ("kinetic_energy", "q, qd", "Kinetic energy T (a number) [J] at angles q [rad] and joint rates qd (6,) [rad/s]. Here you may use dyn.H(q).",
         "## 4. Kinetic energy\n\nThe mass matrix is what turns joint rates into kinetic energy: $T = \\tfrac12\\,\\dot q^T H(q)\\,\\dot q$."),
        ("holding_torque", "q, payload", "Torques (6,) [N m] the servos must give to hold the arm still at q with a payload of `payload` kg at the tool point. ml.jacobian(q) is the Jacobian of lab 04.",
         "## 5. Holding a marker\n\nStanding still, eq. 1 leaves $F = G(q)$. A payload of mass $m$ at the tool point adds its weight through the top three rows of the Jacobian: $F = G(q) + J_v(q)^T [0, 0, m g]^T$ (lab 05, section 7)."),
    ]),
    "servo_identification": ("Assignment 6 — Servo identification", "lab 07", SETUP_SERVO, "the step-response analysis and identification of section 5.13 (eqs. 8-10)", [
        ("percent_overshoot", "t, position", "Percent overshoot [%] of one step response: samples t (n,) [s] and position (n,) [rad]. theta_0 is the first sample, theta_ss the mean of the last 10 % of the samples (at least 3), theta_max the largest sample.",
         "## 1. Percent overshoot\n\nThe step starts at the first sample and rises (lab 07, section 3): $\\%OS = 100\\,\\dfrac{\\theta_{max}-\\theta_{ss}}{\\theta_{ss}-\\theta_0}$. Averaging the tail for $\\theta_{ss}$ makes it less sensitive to noise: use `max(3, int(0.1 * len(position)))` samples."),
        ("zeta_from_overshoot", "percent", "Damping ratio zeta of a second-order step with `percent` overshoot [%], 0 < percent < 100.",
         "## 2. The damping ratio (eq. 8)\n\n$\\zeta = \\dfrac{-\\ln(\\%OS/100)}{\\sqrt{\\pi^2 + \\ln^2(\\%OS/100)}}$."),
        ("natural_frequency", "peak_time, zeta", "Natural frequency w_n [rad/s] from the peak time T_p [s] after the step and the damping ratio.",
         "## 3. The natural frequency (eq. 8)\n\nThe response peaks half a damped period after the step: $\\omega_n = \\dfrac{\\pi}{T_p\\sqrt{1-\\zeta^2}}$."),
        ("alpha_beta", "zeta, wn", "The pair [alpha, beta] = [2 zeta w_n, w_n^2] of eq. 9 (an array of 2).",
         "## 4. What one load tells (eq. 9)\n\nUnder a load $J_m$ the servo obeys $\\ddot\\theta + \\alpha\\dot\\theta + \\beta\\theta = \\beta\\theta_d$ with $\\alpha = 2\\zeta\\omega_n = c/(a + J_m)$ and $\\beta = \\omega_n^2 = k/(a + J_m)$. (The report calls β \"ω_n\"; it is ω_n².)"),
        ("identify_servo", "loads, pairs", "Least-squares (a, c, k), an array of 3, from loads (M,) [kg m^2] and the measured pairs (M, 2) of [alpha, beta], one row a load.",
         "## 5. Identification by least squares (eq. 10)\n\nEach load gives two equations linear in $x = (a, c, k)$: $-\\alpha_m a + c = \\alpha_m J_m$ and $-\\beta_m a + k = \\beta_m J_m$. Stack the rows for every load into $A x = y$ and solve with `np.linalg.lstsq` (lab 07, section 4)."),
    ]),
    "writing": ("Assignment 7 — Writing", "lab 11", SETUP_WRITE, "writing with the marker, requirement 4.3.8", [
        ("place_on_sheet", "points, height, origin, z", "Marker-tip points (n, 3) [m]: letter points (n, 2) of a letter 1 unit high, scaled to `height` [m], moved by `origin` (2,) [m] and put at height z [m].",
         "## 1. Letters on the sheet\n\n`text_strokes` gives each letter as polylines in the letter's own coordinates. To write, scale them to the letter height, shift them to where the text starts on the sheet, and add the sheet's height: $[x, y] \\cdot h + o$, then $z$."),
        ("azimuth", "p", "Azimuth [rad] of the point p (3,) [m] seen from the base: the angle joint 1 turns so that the arm's +y axis points at p, atan2(-x, y).",
         "## 2. Facing the point\n\nAt q = 0 the arm reaches along $+y$. Turning joint 1 by $\\phi$ points it at $(-\\sin\\phi, \\cos\\phi)$, so the point $p$ needs $\\phi = \\operatorname{atan2}(-x, y)$."),
        ("marker_orientation", "p", "Tool rotation (3, 3) that holds the marker straight down at p, turned with the azimuth of p: Rz(azimuth) @ Rx(-90 deg).",
         "## 3. Marker down\n\nThe marker runs along the tool's $y$ axis. $R_x(-90°)$ turns $y$ to $-z$ (the home pose), and $R_z(\\phi)$ turns it with the arm so the wrist stays near home."),
        ("tool_point", "tip, R", "The tool point p (3,) [m] that puts the marker tip at `tip` (3,) [m] with the tool rotation R: p = tip - R @ tip_offset.",
         "## 4. From the marker tip to the tool point\n\nIK places the tool point, not the tip. The tip sits `tip_offset` away in the tool frame, so $p_\\text{tool} = p_\\text{tip} - R\\,t_\\text{offset}$."),
        ("stroke_time", "points, speed", "Time [s] to draw the polyline points (n, 3) [m] at a constant tip speed `speed` [m/s].",
         "## 5. How long it takes\n\nThe length of a polyline is the sum of its segments' lengths; at a constant speed the time is length / speed."),
    ]),
}


def blank(name, args, doc):
    return f'def {name}({args}):\n    """{doc}"""\n    raise NotImplementedError("write {name}")'


def build(stem, title, lab, setup, verifies, tasks, rules=RULES):
    nb = nbformat.v4.new_notebook()
    nb.metadata = {"kernelspec": {"display_name": "Python 3", "language": "python", "name": "python3"},
                   "language_info": {"name": "python"}}
    total = sum(CHECKS[name].points for name, *_ in tasks)
    intro = (f"# {title}\n\nThe graded version of {lab}. It verifies {verifies} of the design report. "
             f"{len(tasks)} functions, {total} points.\n\n{rules}")
    cells = [nbformat.v4.new_markdown_cell(intro, id="intro"), nbformat.v4.new_code_cell(setup, id="setup")]
    for count, (name, args, doc, prose, *extra) in enumerate(tasks, start=1):
        picture, self_check = extra or (None, None)
        cells.append(nbformat.v4.new_markdown_cell(prose, id=f"task-{name}"))
        if picture:
            cells.append(nbformat.v4.new_code_cell(picture, id=f"picture-{name}"))
        cells.append(nbformat.v4.new_code_cell(blank(name, args, doc), id=f"answer-{name}",
                                               metadata={"tags": ["answer"]}))
        check = nbformat.v4.new_code_cell(f"# NBVAL_CHECK_OUTPUT\ngrading.check_{name}({name})",
                                          id=f"check-{name}", metadata={"tags": ["check"]})
        check.execution_count = count
        check.outputs = [nbformat.v4.new_output("stream", name="stdout",
                                                text=verdict_pass(name, CHECKS[name].points) + "\n")]
        cells.append(check)
        if self_check:
            cells.append(nbformat.v4.new_code_cell(self_check, id=f"self-check-{name}"))
    cells.append(nbformat.v4.new_markdown_cell(
        "## Hand in\n\nRestart the kernel, run every cell, save, and hand in this notebook.", id="hand-in"))
    nb.cells = cells
    nbformat.validate(nb)
    nbformat.write(nb, str(ROOT / "assignments" / f"{stem}.ipynb"))


if __name__ == "__main__":
    for stem, spec in ASSIGNMENTS.items():
        build(stem, *spec)
        print("wrote", f"assignments/{stem}.ipynb")
    for stem, spec in HIGH_SCHOOL.items():
        build(stem, *spec, rules=RULES + "\n\n" + RULES_PARTIAL)
        print("wrote", f"assignments/{stem}.ipynb")
