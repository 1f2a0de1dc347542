"""Lab 03a: Reaching a point (core track), and its answer key."""

from .cells import Key, code, exercise, info, md, section

STEM = "03a_reaching_a_point"
TITLE = "Lab 03a: Reaching a point"

SETUP = """
    import math

    import numpy as np
    import matplotlib.pyplot as plt

    import meiosis_lab as ml

    model = ml.load_model()
    L = model.lengths                          # link lengths [m], from the arm's model file
    upper_mm = L["l2"] * 1000                  # shoulder to elbow
    fore_mm = (L["l3"] + L["l4"]) * 1000       # elbow to wrist centre
    tool_mm = L["l5"] * 1000                   # wrist centre to tool point
    shoulder_mm = (L["lb"] + L["l1"]) * 1000   # shoulder height above the table
    (q2_min, q2_max), (q3_min, q3_max) = np.degrees(model.limits[1:3])


    def wrist_2link(q2_deg, q3_deg):
        # lab 01a: (forward, up) of the elbow and the wrist centre [mm], from the shoulder
        a, b = np.radians(q2_deg), np.radians(np.add(q2_deg, q3_deg))
        elbow = np.stack([upper_mm * np.cos(a), upper_mm * np.sin(a)], axis=-1)
        return elbow, elbow + np.stack([fore_mm * np.cos(b), fore_mm * np.sin(b)], axis=-1)
    """

IK = """
    def two_link_ik(forward_mm, up_mm, elbow="up"):
        # shoulder and elbow angles [deg] that put the wrist centre at (forward, up) from the shoulder
        a, b = upper_mm, fore_mm
        c = math.hypot(forward_mm, up_mm)                   # shoulder to wrist: the third side
        if not abs(a - b) <= c <= a + b:
            raise ValueError(f"the wrist centre at {c:.1f} mm from the shoulder is out of reach: "
                             f"a triangle with sides {a:.0f} and {b:.0f} mm needs the third side "
                             f"between {abs(a - b):.0f} and {a + b:.0f} mm; move the point closer.")
        C = math.degrees(math.acos((a**2 + b**2 - c**2) / (2 * a * b)))   # inside angle at the elbow
        B = math.degrees(math.acos((a**2 + c**2 - b**2) / (2 * a * c)))   # inside angle at the shoulder
        line = math.degrees(math.atan2(up_mm, forward_mm))                 # direction of the line
        if elbow == "up":
            return line + B, C - 180          # q3 < 0: the kit's elbow
        return line - B, 180 - C              # elbow down: q3 > 0, outside the kit's limits
    """

LAB = [
    info(TITLE, "core", "lab 01a (sine, cosine, the two-link arm and `wrist_2link`); the law of "
         "cosines from maths class helps but is explained here.", 2, """
        **Learning goals.** By the end of this lab you can

        1. find the elbow angle that reaches a point with the law of cosines,
           $c^2 = a^2 + b^2 - 2ab\\cos C$, and say why the kit's $q_3$ then appears with a plus sign;
        2. use `atan2` to get the direction of a point in any of the four quadrants;
        3. find the two answers, elbow up and elbow down, and say which one the arm can use;
        4. recognise a point out of reach, and read what the kit says about it;
        5. see the six-joint arm as a turntable, a two-link arm and a wrist, move the simulated
           arm there with `move_to`, and check your angles against the kit's `ml.ik`.
        """),
    code(SETUP),
    section("core", "1. Play first: drag the target", """
        Forward kinematics (lab 01a) went from angles to a point. **Inverse kinematics** goes back:
        from a point, find the angles. Here the kit does it for you (`ml.ik_nearest`). Drag the
        target, a point straight in front of the base, and the arm reaches for it with the gripper
        pointing down.

        **Predict, then observe.**
        1. When the target moves farther away, does the elbow open ($q_3$ toward 0) or close?
        2. What happens when you drag it very far, or very close to the base?
        """),
    code("""
        import ipywidgets as widgets


        def reach(forward_mm, height_mm):
            p, R = ml.vector_to_pose([0, forward_mm, height_mm, -90, 0, 0])
            fig, ax = plt.subplots(figsize=(5, 4))
            ax.plot(forward_mm, height_mm, "x", color="C3", ms=12, mew=3)
            try:
                q = ml.ik_nearest(p, R, model.home)
                r, _ = ml.fk_frames(q)
                ax.plot(r[1:, 1] * 1000, r[1:, 2] * 1000, "o-", lw=4, color="#2659a0")
                title = f"q2 = {np.degrees(q[1]):.1f} deg, q3 = {np.degrees(q[2]):.1f} deg"
            except ml.MeiosisError as error:
                title = f"{type(error).__name__}"
                print(error)
            ax.plot([-100, 650], [0, 0], color="0.5")
            ax.set(xlim=(-100, 650), ylim=(-50, 650), aspect="equal", xlabel="forward [mm]",
                   ylabel="height [mm]", title=title)
            plt.show()


        widgets.interact(reach, forward_mm=widgets.FloatSlider(300, min=0, max=700, step=5),
                         height_mm=widgets.FloatSlider(100, min=0, max=600, step=5));
        """),
    md("""
        Farther away, the elbow opens; very far, the kit refuses and says by how many millimetres
        the point is out of reach; very close, the elbow cannot fold tightly enough. This lab
        builds that calculation yourself, from a triangle.
        """),
    section("core", "2. The triangle and the law of cosines", """
        Shoulder, elbow and wrist centre make a triangle. Two sides are fixed, the upper arm
        $a = \\ell_2$ = 250 mm and the forearm $b = \\ell_3 + \\ell_4$ = 280 mm. The third side $c$ is
        the distance from the shoulder to the point: Pythagoras, $c = \\sqrt{\\text{forward}^2 +
        \\text{up}^2}$. The law of cosines gives the triangle's inside angle $C$ at the elbow:

        $$c^2 = a^2 + b^2 - 2ab\\cos C \\qquad\\Longrightarrow\\qquad
          \\cos C = \\frac{a^2 + b^2 - c^2}{2ab}.$$

        The kit's $q_3$ is not $C$. It is the **bend**: how far the forearm turns away from the
        straight line of the upper arm (lab 01a), downward, so negative. A straight elbow is
        $C = 180°$ and $q_3 = 0$; so

        $$q_3 = C - 180°, \\qquad \\cos C = \\cos(180° + q_3) = -\\cos q_3 ,$$

        and the law of cosines, written with the kit's angle, changes its sign:

        $$c^2 = \\ell_2^2 + (\\ell_3 + \\ell_4)^2 + 2\\,\\ell_2(\\ell_3 + \\ell_4)\\cos q_3 .$$

        That plus sign in lab 03 is not a mistake: it is the same law, with the outside angle.
        Check both forms on a point:
        """),
    code("""
        forward, up = 300.0, 100.0                         # the wrist centre, from the shoulder [mm]
        c = math.hypot(forward, up)
        C = math.degrees(math.acos((upper_mm**2 + fore_mm**2 - c**2) / (2 * upper_mm * fore_mm)))
        q3 = C - 180
        print(f"c = {c:.1f} mm, inside angle C = {C:.1f} deg, kit's elbow q3 = {q3:.1f} deg")
        plus = upper_mm**2 + fore_mm**2 + 2 * upper_mm * fore_mm * math.cos(math.radians(q3))
        print(f"plus-sign form: c^2 = {plus:.1f}, Pythagoras: c^2 = {c**2:.1f}")
        """, check=True),
    exercise("03a.1", """
        The wrist centre must be 400 mm forward and 150 mm below the shoulder. Compute $c$, the
        inside angle $C$ and the kit's elbow angle $q_3$. Is $q_3$ inside the elbow's limits
        ($-150.6°$ to $-19.3°$)?
        """, """
        Below the shoulder means up = $-150$ mm; the square makes the sign vanish. Use
        `math.acos`, which answers in radians, and `math.degrees`.
        """),
    section("core", "3. atan2: a direction in all four quadrants", """
        The elbow angle fixes the triangle's shape; the shoulder must still point it at the
        target. Which way is the point $(x, y)$ from the origin? Your calculator's $\\tan^{-1}(y/x)$
        cannot tell $(1, 1)$ from $(-1, -1)$: both have $y/x = 1$. It always answers between
        $-90°$ and $90°$, the right half of the circle. `atan2(y, x)` takes the two numbers apart,
        looks at their signs, and answers anywhere from $-180°$ to $180°$.

        **Predict, then observe.** Set the point in each quadrant with the sliders. Where do the
        two answers agree, and where not?
        """),
    code("""
        def direction(x, y):
            fig, ax = plt.subplots(figsize=(4.5, 4.5))
            ax.plot([0, x], [0, y], "o-", color="#2659a0")
            ax.axhline(0, color="0.8"); ax.axvline(0, color="0.8")
            naive = math.degrees(math.atan(y / x)) if x != 0 else float("nan")
            ax.set(xlim=(-1.1, 1.1), ylim=(-1.1, 1.1), aspect="equal",
                   title=f"atan(y/x) = {naive:.1f} deg\\natan2(y, x) = {math.degrees(math.atan2(y, x)):.1f} deg")
            plt.show()


        widgets.interact(direction, x=widgets.FloatSlider(-0.5, min=-1, max=1, step=0.05),
                         y=widgets.FloatSlider(0.8, min=-1, max=1, step=0.05));
        """),
    code("""
        for x, y in ((1, 1), (-1, 1), (-1, -1), (1, -1)):
            print(f"({x:2d}, {y:2d}): atan(y/x) = {math.degrees(math.atan(y / x)):6.1f} deg, "
                  f"atan2(y, x) = {math.degrees(math.atan2(y, x)):6.1f} deg")
        """, check=True),
    md("""
        In the right half ($x > 0$) they agree; in the left half `atan` is off by 180°. Note the
        order: `atan2(y, x)`, the **up** number first.
        """),
    exercise("03a.2", """
        Predict `atan2(y, x)` in degrees for the points $(-1, 0)$, $(0, -1)$ and $(-3, -3)$, then
        check with `math.atan2`. Why does `math.atan(y / x)` fail completely for $(0, -1)$?
        """, """
        Draw each point. Straight left is half a turn; straight down is a quarter turn clockwise.
        What is $-1 / 0$?
        """),
    section("core", "4. The shoulder angle, and the whole two-link answer", """
        The line from the shoulder to the point has the direction `atan2(up, forward)`. The upper
        arm is turned from that line by the triangle's inside angle $B$ at the shoulder, again by
        the law of cosines, $b^2 = a^2 + c^2 - 2ac\\cos B$. With the elbow bent downward ($q_3 < 0$)
        the upper arm lies *above* the line:

        $$q_2 = \\operatorname{atan2}(\\text{up}, \\text{forward}) + B, \\qquad q_3 = C - 180°.$$

        Here it is as a function. It refuses a point that no triangle can reach (section 6).
        """),
    code(IK),
    md("""
        A round trip tests it: angles $\\to$ point with lab 01a's `wrist_2link`, then point $\\to$
        angles with `two_link_ik`, at 1000 random angles inside the limits. The angles must come
        back.
        """),
    code("""
        rng = np.random.default_rng(3)
        q2s, q3s = rng.uniform(q2_min, q2_max, 1000), rng.uniform(q3_min, q3_max, 1000)
        _, wrists = wrist_2link(q2s, q3s)
        back = np.array([two_link_ik(f, u) for f, u in wrists])
        worst = np.abs(back - np.c_[q2s, q3s]).max()
        print(f"1000 round trips, largest angle error below 1e-9 deg: {worst < 1e-9}")
        """, check=True),
    section("core", "5. Elbow up and elbow down: two answers", """
        Two triangles with the same sides reach the same point: one with the elbow above the line,
        one mirrored below it. The second answer is $q_2 = \\operatorname{atan2} - B$,
        $q_3 = 180° - C$: a *positive* bend.
        """),
    code("""
        target = (350.0, 50.0)
        fig, ax = plt.subplots(figsize=(5, 4))
        for elbow, color in (("up", "#2659a0"), ("down", "C1")):
            q2, q3 = two_link_ik(*target, elbow=elbow)
            e, w = wrist_2link(q2, q3)
            ax.plot([0, e[0], w[0]], [0, e[1], w[1]], "o-", lw=3, color=color,
                    label=f"elbow {elbow}: q2 = {q2:.1f}, q3 = {q3:.1f} deg")
        ax.plot(*target, "x", color="C3", ms=12, mew=3)
        ax.set(aspect="equal", xlabel="forward from the shoulder [mm]", ylabel="up [mm]")
        ax.legend(fontsize=8, loc="upper right")
        plt.show()
        """),
    md("""
        MEIOSIS can only use elbow up: its elbow limits are $-150.6°$ to $-19.3°$, always
        negative. The kit's `ml.ik(..., within_limits=False)` lists every mathematical answer,
        including the ones the joints cannot reach; both of ours are among them:
        """),
    code("""
        p, R = ml.vector_to_pose([0, 300, 100, -90, 0, 0])       # gripper pointing down
        centre = (p - L["l5"] * R[:, 1]) * 1000                  # wrist centre [mm], see section 7
        forward, up = centre[1], centre[2] - shoulder_mm
        every = np.degrees(ml.ik(p, R, within_limits=False))     # all branches, limits ignored
        for elbow in ("up", "down"):
            q2, q3 = two_link_ik(forward, up, elbow)
            found = np.any(np.all(np.abs(every[:, 1:3] - [q2, q3]) < 1e-6, axis=1))
            inside = q3_min <= q3 <= q3_max
            print(f"elbow {elbow:4s}: q2 = {q2:6.1f}, q3 = {q3:6.1f} deg; among ml.ik's answers: {found}; "
                  f"inside the limits: {inside}")
        print("ml.ik inside the limits:", np.degrees(ml.ik(p, R))[:, 1:3].round(1))
        """, check=True),
    exercise("03a.3", """
        For the wrist centre 200 mm forward and 250 mm above the shoulder, compute both answers
        with `two_link_ik`. Check each one with `wrist_2link`, and say which one MEIOSIS can use.
        """, """
        `two_link_ik(200, 250, elbow="down")` gives the mirrored triangle. The kit's elbow needs
        $-150.6° \\le q_3 \\le -19.3°$, and its shoulder $-9.7° \\le q_2 \\le 177.5°$.
        """),
    section("core", "6. A point out of reach", """
        A triangle exists only if each side is shorter than the other two together: $c$ must lie
        between $|a - b|$ = 30 mm and $a + b$ = 530 mm. Outside that, $\\cos C$ would be more than 1
        or less than $-1$, and no angle has such a cosine (`math.acos` would raise an error; numpy
        would give `nan`, "not a number"). `two_link_ik` says so in words instead. The kit says
        more: how far out, and what to do.
        """),
    code("""
        try:
            two_link_ik(600, 0)
        except ValueError as error:
            print("two_link_ik(600, 0) ->", error)
        far = [0, 600 + tool_mm, shoulder_mm, 0, 0, 0]      # the wrist centre 600 mm ahead, gripper forward
        try:
            ml.ik(*ml.vector_to_pose(far))
        except ml.MeiosisError as error:
            print("ml.ik ->", type(error).__name__ + ":", error)
        """, check=True),
    md("""
        Between the triangle's limit and the ring of lab 01a there is a second kind of "no": a
        triangle exists, but the elbow would have to straighten past its limit of $-19.3°$. The
        kit then raises a `JointLimitError` that names the joint:
        """),
    code("""
        almost = [0, 526 + tool_mm, shoulder_mm, 0, 0, 0]   # wrist centre 526 mm ahead: < 530, > 522.5
        print("two-link answer:", np.round(two_link_ik(526, 0), 1), "deg")
        try:
            ml.ik(*ml.vector_to_pose(almost))
        except ml.MeiosisError as error:
            print("ml.ik ->", type(error).__name__ + ":", error)
        """, check=True),
    exercise("03a.4", """
        Put the tool at `[0, y, 220.8, 0, 0, 0]` (gripper pointing forward, at the shoulder's
        height) and find, to the millimetre, the largest `y` the kit accepts. Explain the number
        with lab 01a's ring.
        """, """
        The wrist centre is 52.5 mm behind the tool point. The ring's outer edge is the elbow at
        $q_3 = -19.3°$. Try values of `y` in a loop inside `try`/`except ml.MeiosisError`.
        """),
    section("core", "7. Six joints: a turntable, a two-link arm and a wrist", """
        The whole arm is three simple machines stacked:

        1. **The wrist centre.** The last link, $\\ell_5$ = 52.5 mm, points along the tool's
           approach axis. `R[:, 1]` is that axis: column 1 of the rotation matrix, counting from 0
           as Python does (the tool's y axis). So the wrist centre is
           $p_c = p - \\ell_5\\,R_{:,1}$. Pointing down, it is simply 52.5 mm above the tool point.
        2. **The turntable** $q_1$ turns the arm's plane toward the wrist centre. At $q_1 = 0$ the
           arm points along $+y$, and a positive $q_1$ turns it toward $-x$ (counter-clockwise seen
           from above): $q_1 = \\operatorname{atan2}(-x_c, y_c)$.
        3. **The two-link arm** $q_2$, $q_3$ reaches the wrist centre in that plane: forward
           $= \\sqrt{x_c^2 + y_c^2}$, up $= z_c - 220.8$ mm.
        4. **The wrist** $q_4, q_5, q_6$ turns the gripper to the asked orientation (section 8).

        **Predict:** for a target to the front-left of the base, is $q_1$ positive or negative?
        """),
    code("""
        pose = [-150, 250, 80, -90, 0, 0]                 # front left, gripper pointing down
        p, R = ml.vector_to_pose(pose)
        xc, yc, zc = (p - L["l5"] * R[:, 1]) * 1000       # wrist centre [mm]
        q1 = math.degrees(math.atan2(-xc, yc))
        q2, q3 = two_link_ik(math.hypot(xc, yc), zc - shoulder_mm)
        print(f"by hand: q1 = {q1:.2f}, q2 = {q2:.2f}, q3 = {q3:.2f} deg")
        kit = np.degrees(ml.ik(p, R))
        print("ml.ik:  ", kit.round(2))
        print("the same first three joints:", bool(np.allclose(kit[:, :3], [q1, q2, q3], atol=1e-6)))
        """, check=True),
    md("""
        Now on the simulated arm. `move_to` solves the same inverse kinematics and moves the six
        servos; we compare where the joints went with our angles, and where the tool went with
        the target.
        """),
    code("""
        arm = ml.SimArm(compensation="offset", speed=0.25, settle=1.0)
        arm.move_to(pose)
        print("joints [deg]:", np.degrees(arm.q).round(1) + 0.0)
        """),
    code("""
        reached, _ = ml.fk(arm.q)
        miss = np.linalg.norm(reached * 1000 - pose[:3])
        print(f"first three within 1 deg of ours: {bool(np.allclose(np.degrees(arm.q[:3]), [q1, q2, q3], atol=1.0))}; "
              f"tool within 2 mm of the target: {miss < 2}")
        """, check=True),
    md("""
        The simulated servos stop a fraction of a degree short, as real ones do (lab 08 explains
        why and how to aim past it).
        """),
    exercise("03a.5", """
        Compute $q_1$, $q_2$, $q_3$ by hand (turntable, wrist centre, two-link arm) for the pose
        `[120, 320, 40, -90, 0, 0]`, check them against `ml.ik`, then send the simulated arm there
        with `move_to` and measure how far the tool ends from the target in mm.
        """, """
        Copy the two cells above and change the pose. $x$ is positive now: which way does the
        turntable turn?
        """),
    section("going-further", "8. The wrist's three angles", """
        With $q_1, q_2, q_3$ known, the forearm's frame is $T_3 = R_z(q_1)R_x(q_2 + q_3)$, and the
        wrist must make up the rest of the orientation: $R_y(q_4)R_x(q_5)R_y(q_6) = T_3^\\top R$.
        Lab 03 reads the three angles off that matrix (and there are two ways, the wrist's own
        two answers). A check that the kit's answer does exactly that:
        """),
    code("""
        q = np.radians(kit[0])
        rest = (ml.rotz(q[0]) @ ml.rotx(q[1] + q[2])).T @ R
        print("Ry(q4) Rx(q5) Ry(q6) = T3^T R:",
              bool(np.allclose(ml.roty(q[3]) @ ml.rotx(q[4]) @ ml.roty(q[5]), rest, atol=1e-12)))
        """, check=True),
    section("core", "Summary", """
        * The law of cosines $c^2 = a^2 + b^2 - 2ab\\cos C$ gives the elbow's inside angle $C$. The
          kit's $q_3 = C - 180°$ is the bend, so with it the law reads
          $c^2 = \\ell_2^2 + (\\ell_3+\\ell_4)^2 + 2\\ell_2(\\ell_3+\\ell_4)\\cos q_3$: plus, not minus.
        * `atan2(y, x)` gives a direction in all four quadrants; `atan(y/x)` only in the right half.
        * $q_2 = \\operatorname{atan2}(\\text{up}, \\text{forward}) + B$. Elbow up and elbow down both
          reach the point; MEIOSIS's limits ($q_3 < 0$) allow only elbow up.
        * Beyond 530 mm no triangle exists (`UnreachableError`); between 522.5 and 530 mm the elbow
          would leave its limit (`JointLimitError`).
        * Six joints = turntable $q_1 = \\operatorname{atan2}(-x_c, y_c)$ + two-link arm to the
          wrist centre $p - \\ell_5 R_{:,1}$ + wrist. `ml.ik` and `move_to` agree with the hand
          calculation.

        Next: the workspace (lab 09, core sections) and writing (lab 11).
        """),
]

KEY = Key(TITLE, SETUP + IK)
KEY.answer("03a.1", """
    c = √(400² + 150²) = 427.2 mm; cos C = (250² + 280² − 427.2²)/(2·250·280) = −0.297, C = 107.3°,
    q3 = −72.7°: inside the limits.
    """, """
    c = math.hypot(400, -150)
    C = math.degrees(math.acos((upper_mm**2 + fore_mm**2 - c**2) / (2 * upper_mm * fore_mm)))
    q3 = C - 180
    print(f"c = {c:.1f} mm, C = {C:.1f} deg, q3 = {q3:.1f} deg")
    assert q3_min <= q3 <= q3_max
    q2, q3_ik = two_link_ik(400, -150)
    assert math.isclose(q3, q3_ik)
    assert np.allclose(wrist_2link(q2, q3)[1], [400, -150], atol=1e-9)
    """)
KEY.answer("03a.2", """
    (−1, 0): 180°; (0, −1): −90°; (−3, −3): −135°. For (0, −1), y/x = −1/0: Python raises
    ZeroDivisionError, there is no number to take the arctangent of.
    """, """
    answers = [math.degrees(math.atan2(y, x)) for x, y in ((-1, 0), (0, -1), (-3, -3))]
    print(answers)
    assert np.allclose(answers, [180, -90, -135])
    try:
        math.atan(-1 / 0)
        raise AssertionError("dividing by zero should fail")
    except ZeroDivisionError:
        pass
    """)
KEY.answer("03a.3", """
    Elbow up: q2 ≈ 108.6°, q3 ≈ −105.9° (inside the limits). Elbow down: q2 ≈ −5.9°, q3 ≈ +105.9°,
    outside the kit's elbow range. Both put the wrist at (200, 250).
    """, """
    up, down = two_link_ik(200, 250, "up"), two_link_ik(200, 250, "down")
    print("elbow up:", np.round(up, 1), " elbow down:", np.round(down, 1))
    for q2, q3 in (up, down):
        assert np.allclose(wrist_2link(q2, q3)[1], [200, 250], atol=1e-9)
    assert q2_min <= up[0] <= q2_max and q3_min <= up[1] <= q3_max
    assert down[1] > 0
    """)
KEY.answer("03a.4", """
    The largest accepted y is 575 mm: the wrist centre 575 − 52.5 = 522.5 mm ahead, the ring's
    outer edge with the elbow at its limit −19.3°. At 576 mm the kit raises JointLimitError
    (the elbow); beyond 582.5 mm, UnreachableError.
    """, """
    accepted = []
    for y in range(560, 600):
        try:
            ml.ik(*ml.vector_to_pose([0, y, shoulder_mm, 0, 0, 0]))
            accepted.append(y)
        except ml.MeiosisError:
            pass
    edge = math.sqrt(upper_mm**2 + fore_mm**2 + 2 * upper_mm * fore_mm * math.cos(math.radians(q3_max)))
    print(f"largest y: {max(accepted)} mm; ring edge + l5 = {edge + tool_mm:.1f} mm")
    assert max(accepted) == math.floor(edge + tool_mm)
    """)
KEY.answer("03a.5", """
    x > 0 (to the right), so the turntable turns clockwise: q1 = atan2(−120, 320) ≈ −20.6°. The
    hand values match ml.ik; the simulated tool ends within about a millimetre of the target.
    """, """
    pose = [120, 320, 40, -90, 0, 0]
    p, R = ml.vector_to_pose(pose)
    xc, yc, zc = (p - L["l5"] * R[:, 1]) * 1000
    q1 = math.degrees(math.atan2(-xc, yc))
    q2, q3 = two_link_ik(math.hypot(xc, yc), zc - shoulder_mm)
    kit = np.degrees(ml.ik(p, R))
    print(f"by hand {q1:.2f}, {q2:.2f}, {q3:.2f}; ml.ik {kit[:, :3].round(2)}")
    assert q1 < 0 and np.allclose(kit[:, :3], [q1, q2, q3], atol=1e-6)
    arm = ml.SimArm(compensation="offset", speed=0.25, settle=1.0)
    arm.move_to(pose)
    miss = np.linalg.norm(ml.fk(arm.q)[0] * 1000 - pose[:3])
    print(f"the tool ends {miss:.2f} mm from the target")
    assert miss < 3
    """)
