"""Lab 01a: Angles and a two-link arm (core track), and its answer key."""

from .cells import Key, code, exercise, info, md, section

STEM = "01a_angles_and_two_link_arm"
TITLE = "Lab 01a: Angles and a two-link arm"

SETUP = """
    import numpy as np
    import matplotlib.pyplot as plt

    import meiosis_lab as ml

    model = ml.load_model()
    L = model.lengths                          # link lengths [m], read from the arm's model file
    upper_mm = L["l2"] * 1000                  # shoulder to elbow
    fore_mm = (L["l3"] + L["l4"]) * 1000       # elbow to wrist centre
    shoulder_mm = (L["lb"] + L["l1"]) * 1000   # height of the shoulder above the table
    (q2_min, q2_max), (q3_min, q3_max) = np.degrees(model.limits[1:3])
    """

LAB = [
    info(TITLE, "core", "lab 00a (running cells, lists, numpy) or some Python; sine and cosine in "
         "a right triangle (SOH-CAH-TOA) from maths class.", 2, """
        **Learning goals.** By the end of this lab you can

        1. say where a point on a circle is with sine and cosine, for any angle;
        2. change degrees into radians and say why the kit uses radians;
        3. see the arm's shoulder ($q_2$) and elbow ($q_3$) as a two-link arm in a vertical plane;
        4. compute where the elbow and the wrist are with trigonometry, and check it against the
           kit's own forward kinematics `ml.fk`;
        5. draw the ring of points the wrist can reach, and explain its two edges.

        ![The MEIOSIS arm with its joints and links labelled](img/arm_labelled.png)
        """),
    code(SETUP + """
    print(f"upper arm {upper_mm:.1f} mm, forearm to the wrist {fore_mm:.1f} mm, shoulder "
          f"{shoulder_mm:.1f} mm above the table")
    print(f"shoulder q2: {q2_min:.1f} to {q2_max:.1f} deg; elbow q3: {q3_min:.1f} to {q3_max:.1f} deg")
    """, check=True),
    section("core", "1. Play first: shoulder and elbow sliders", """
        Seen from the side, with the turntable (joint 1) at zero, the arm's shoulder and elbow move
        it in one vertical plane: a **two-link arm**. The cell below draws it with the kit's own
        forward kinematics, `ml.fk_frames` (you will compute the same points yourself in
        section 5). Move the sliders.

        **Predict, then observe.**
        1. Keep the elbow still and raise the shoulder. Does the wrist go straight up, or up and
           back?
        2. Which slider changes how far the wrist is from the shoulder, and which one does not?
        """),
    code("""
        import ipywidgets as widgets


        def side_view(shoulder_deg, elbow_deg, ax=None):
            # the arm seen from the side: shoulder, elbow, wrist centre (points r2, r3, r5 of the kit)
            q = np.radians([0, shoulder_deg, elbow_deg, 0, -90, 0])
            r, _ = ml.fk_frames(q)
            y, z = r[[1, 2, 4], 1] * 1000, r[[1, 2, 4], 2] * 1000
            ax = ax or plt.subplots(figsize=(5, 4))[1]
            ax.plot(y, z, "o-", lw=4, color="#2659a0")
            ax.plot([-350, 600], [0, 0], color="0.5")                    # the table
            distance = np.hypot(y[2] - y[0], z[2] - z[0])
            ax.set(xlim=(-350, 600), ylim=(-50, 750), aspect="equal", xlabel="forward [mm]",
                   ylabel="height [mm]", title=f"wrist {distance:.0f} mm from the shoulder")
            return ax


        def play(shoulder_deg, elbow_deg):
            side_view(shoulder_deg, elbow_deg)
            plt.show()


        widgets.interact(play, shoulder_deg=widgets.FloatSlider(60, min=q2_min, max=q2_max),
                         elbow_deg=widgets.FloatSlider(-100, min=q3_min, max=q3_max));
        """),
    md("""
        Raising the shoulder swings the whole arm, elbow and wrist together, around the shoulder:
        the wrist moves along a circle, up *and* back. Only the elbow changes the distance from the
        shoulder to the wrist. And the elbow slider never goes above $-19.3°$: the elbow always
        bends downward, never straight and never upward. Sections 2 to 6 explain all three.
        """),
    section("core", "2. Sine and cosine on the unit circle", """
        Put a point on a circle of radius 1 at the angle $\\theta$, measured from the right,
        counter-clockwise. In a right triangle, cosine is adjacent over hypotenuse and sine is
        opposite over hypotenuse; with a hypotenuse of 1 they are simply the point's coordinates:

        $$x = \\cos\\theta, \\qquad y = \\sin\\theta .$$

        This also works past 90°, where no right triangle with angle $\\theta$ exists: it is how
        sine and cosine are *defined* for any angle. Move the slider and watch the signs.
        """),
    code("""
        def unit_circle(angle_deg):
            t = np.radians(np.linspace(0, 360, 181))
            a = np.radians(angle_deg)
            fig, ax = plt.subplots(figsize=(4, 4))
            ax.plot(np.cos(t), np.sin(t), color="0.7")
            ax.plot([0, np.cos(a)], [0, np.sin(a)], "o-", color="#2659a0")
            ax.plot([np.cos(a), np.cos(a)], [0, np.sin(a)], "--", color="C1", label="sin = y")
            ax.plot([0, np.cos(a)], [0, 0], "--", color="C2", label="cos = x")
            ax.set(aspect="equal", xlim=(-1.2, 1.2), ylim=(-1.2, 1.2),
                   title=f"cos = {np.cos(a):.3f}, sin = {np.sin(a):.3f}")
            ax.axhline(0, color="0.85", zorder=0); ax.axvline(0, color="0.85", zorder=0)
            ax.legend(loc="lower left", fontsize=8)
            plt.show()


        widgets.interact(unit_circle, angle_deg=widgets.FloatSlider(30, min=-180, max=360, step=5));
        """),
    code("""
        for angle in (0, 30, 45, 60, 90, 135, 180, 270, -30):
            a = np.radians(angle)
            print(f"{angle:4d} deg: cos = {np.round(np.cos(a), 3) + 0.0:6.3f}, sin = {np.round(np.sin(a), 3) + 0.0:6.3f}")
        """, check=True),
    md("""
        Negative angles go clockwise: $-30°$ is below the x axis, so its sine is negative. Keep that
        in mind: the arm's elbow angle is always negative.

        A point on a circle of radius $r$ instead of 1 is $(r\\cos\\theta,\\ r\\sin\\theta)$. That one
        line is all the trigonometry the arm needs.
        """),
    exercise("01a.1", """
        Without running code, say the signs (+ or -) of the cosine and the sine of 120° and of
        210°. Then compute both with numpy and check yourself.
        """, """
        Picture the point on the circle: 120° is in the upper left, 210° in the lower left. Left
        of the centre means x (the cosine) is negative.
        """),
    section("core", "3. Degrees and radians", """
        A full turn is 360 degrees. It is also $2\\pi$ **radians**. A radian measures an angle by
        the arc it cuts: on a circle of radius $r$, an angle of $\\theta$ radians cuts an arc of
        length

        $$s = r\\,\\theta .$$

        That simple formula is why the kit, like all of science, computes in radians. Python's
        `np.sin` and `np.cos` take radians too; `np.radians` and `np.degrees` convert.
        """),
    code("""
        print("a full turn:", np.radians(360), "rad")
        print("1 rad =", round(np.degrees(1.0), 2), "deg")
        print("sin(90) with degrees by mistake:", round(np.sin(90), 3), "(it took 90 radians)")
        print("sin(90 deg):", np.sin(np.radians(90)))
        """, check=True),
    exercise("01a.2", """
        The arm stretched out straight ahead has its tool point 582.5 mm from the shoulder. If the
        shoulder turns by 0.1 rad, how far does the tool point travel along its arc? How many
        degrees is that turn? Check your distance by moving the kit's arm: compare the tool point
        of `ml.fk` at `q = [0, 0, 0, 0, 0, 0]` and at `q = [0, 0.1, 0, 0, 0, 0]`.
        """, """
        $s = r\\theta$ with $r$ in mm and $\\theta$ in radians. The kit's `ml.fk(q)` returns the tool
        point in metres; `np.linalg.norm(a - b)` is the straight distance between two points,
        a little shorter than the arc.
        """),
    section("core", "4. The shoulder and the elbow as a two-link arm", """
        Look at the arm from the side (the picture at the top, or section 1), with the turntable
        $q_1 = 0$ so that it points forward. Put the origin at the shoulder: "forward" is the
        horizontal axis, "up" the vertical one.

        * The **upper arm** (length $\\ell_2$ = 250 mm) leaves the shoulder at the angle $q_2$,
          measured from the forward horizontal, counter-clockwise (up) positive. $q_2 = 0$ is
          straight ahead, $q_2 = 90°$ straight up.
        * The **forearm** (elbow to wrist centre, $\\ell_3 + \\ell_4$ = 280 mm) is turned by $q_3$
          *from the direction of the upper arm*, not from the horizontal. Its own direction is
          therefore $q_2 + q_3$. $q_3 = 0$ would be a straight elbow; $q_3 < 0$ bends it downward.

        So the kit's two joints *are* the two angles of a two-link arm in that plane, with no
        offsets and no sign change:

        | two-link arm | the kit |
        |---|---|
        | first link, length $a$ | upper arm, $\\ell_2$ |
        | second link, length $b$ | forearm to the wrist centre, $\\ell_3 + \\ell_4$ |
        | angle of the first link from the horizontal, $\\theta_1$ | $q_2$ |
        | angle of the second link from the first, $\\theta_2$ | $q_3$ (always negative: limits $-150.6°$ to $-19.3°$) |

        Why this is exactly right follows from how the kit builds the arm (section 7, going
        further); section 5 checks it with numbers.
        """),
    section("core", "5. Forward kinematics by trigonometry", """
        **Forward kinematics** means: from the joint angles, find where the parts of the arm are.
        With the circle formula of section 2, first for the elbow, then for the wrist, which sits
        on a circle of radius $\\ell_3 + \\ell_4$ around the elbow:

        $$\\text{elbow} = (\\ell_2\\cos q_2,\\ \\ell_2\\sin q_2)$$
        $$\\text{wrist} = \\text{elbow} + \\big((\\ell_3+\\ell_4)\\cos(q_2+q_3),\\ (\\ell_3+\\ell_4)\\sin(q_2+q_3)\\big)$$

        (forward, up) from the shoulder. **Predict** before you run: at $q_2 = 60°$,
        $q_3 = -100°$, is the wrist higher or lower than the shoulder?
        """),
    code("""
        def wrist_2link(q2_deg, q3_deg):
            # (forward, up) of the elbow and of the wrist centre [mm], from the shoulder;
            # the angles may be numbers or numpy arrays of many angles
            a, b = np.radians(q2_deg), np.radians(np.add(q2_deg, q3_deg))
            elbow = np.stack([upper_mm * np.cos(a), upper_mm * np.sin(a)], axis=-1)
            wrist = elbow + np.stack([fore_mm * np.cos(b), fore_mm * np.sin(b)], axis=-1)
            return elbow, wrist


        elbow, wrist = wrist_2link(60, -100)
        print("elbow [mm]:", elbow.round(1), " wrist [mm]:", wrist.round(1))
        """, check=True),
    md("""
        Higher, by 36.5 mm, 339.5 mm forward. Did you say lower because the forearm points
        $60° - 100° = -40°$, below the horizontal? It does, but the elbow is 216.5 mm up and the
        forearm only drops $280 \\sin 40° = 180$ mm from there.

        Now the check. The kit's `ml.fk(q, tool=...)` gives the point at an offset from the tool
        point; the wrist centre is $\\ell_5$ = 52.5 mm back along the tool's approach axis
        (its y axis), so `tool=[0, -l5, 0]` asks for the wrist centre. Try 1000 random shoulder
        and elbow angles inside the limits, with random turntable and wrist angles too (the
        turntable turns the plane, so we measure "forward" along the arm's heading):
        """),
    code("""
        rng = np.random.default_rng(1)
        q = rng.uniform(model.limits[:, 0], model.limits[:, 1], size=(1000, 6))
        p, _ = ml.fk(q, tool=[0, -L["l5"], 0])                     # the kit: wrist centre [m]
        heading = np.stack([-np.sin(q[:, 0]), np.cos(q[:, 0])], axis=1)   # the arm's forward, seen from above
        forward_kit = np.sum(p[:, :2] * heading, axis=1) * 1000
        up_kit = p[:, 2] * 1000 - shoulder_mm
        _, wrist = wrist_2link(np.degrees(q[:, 1]), np.degrees(q[:, 2]))
        gap = np.hypot(wrist[:, 0] - forward_kit, wrist[:, 1] - up_kit)
        print(f"largest difference from ml.fk over 1000 poses: below 1e-9 mm: {gap.max() < 1e-9}")
        """, check=True),
    md("""
        The trigonometry and the kit agree to far less than a millionth of a millimetre: the
        shoulder and the elbow really are a two-link arm with $\\theta_1 = q_2$ and
        $\\theta_2 = q_3$, whatever the turntable and the wrist do.
        """),
    exercise("01a.3", """
        With a calculator (or in your head): where is the wrist centre, in mm forward and mm above
        the **table**, for $q_2 = 90°$ and $q_3 = -90°$? Check with `wrist_2link` and with `ml.fk`.
        """, """
        $q_2 = 90°$: the upper arm points straight up. The forearm points at $q_2 + q_3 = 0°$:
        straight ahead. The shoulder is 220.8 mm above the table.
        """),
    exercise("01a.4", """
        **Predict, then observe.** Find shoulder and elbow angles, inside the limits, that put the
        wrist centre at the shoulder's height (up = 0), as far forward as possible. Use the sliders
        of section 1 to find them, then check with `wrist_2link`.
        """, """
        As far as possible means the elbow as straight as the limits allow. If the forearm bends
        down by some angle, the upper arm must tilt up so the two heights cancel:
        $\\ell_2 \\sin q_2 + (\\ell_3 + \\ell_4) \\sin(q_2 + q_3) = 0$.
        """),
    section("core", "6. The reachable ring", """
        Which points can the wrist reach? Try every shoulder and elbow angle in the limits, one
        degree apart, and plot where the wrist lands.
        """),
    code("""
        q2s, q3s = np.meshgrid(np.arange(q2_min, q2_max, 1.0), np.arange(q3_min, q3_max, 1.0))
        _, cloud = wrist_2link(q2s.ravel(), q3s.ravel())
        distance = np.hypot(cloud[:, 0], cloud[:, 1])
        near, far = distance.min(), distance.max()

        fig, ax = plt.subplots(figsize=(6, 5))
        ax.plot(cloud[:, 0], cloud[:, 1] + shoulder_mm, ".", ms=1, color="#9cb8e0")
        t = np.radians(np.linspace(0, 360, 361))
        for radius, name in ((near, "closest"), (far, "farthest")):
            ax.plot(radius * np.cos(t), radius * np.sin(t) + shoulder_mm, lw=1, label=f"{name}: {radius:.0f} mm")
        ax.plot(0, shoulder_mm, "ks", label="shoulder")
        ax.axhline(0, color="0.5")
        ax.set(aspect="equal", xlabel="forward [mm]", ylabel="height above the table [mm]",
               title="where the wrist centre can be (side view)")
        ax.legend(fontsize=8, loc="lower left")
        plt.show()
        """),
    code("""
        print(f"the wrist centre stays {near:.1f} to {far:.1f} mm from the shoulder")
        for q3 in (q3_min, -90, q3_max):
            _, w = wrist_2link(0.0, q3)
            print(f"elbow q3 = {q3:6.1f} deg -> {np.hypot(*w):.1f} mm, whatever the shoulder does")
        """, check=True),
    md("""
        The points fill part of a **ring** around the shoulder. Its inner edge is the elbow folded
        as far as it goes ($q_3 = -150.6°$), its outer edge the elbow as straight as it goes
        ($q_3 = -19.3°$): the distance from the shoulder depends on the elbow alone (section 1's
        second prediction). The shoulder's limits bite a piece out of the ring behind and below
        the shoulder: the upper arm cannot swing below $-9.7°$ in front or past $177.5°$ behind.
        Some points in front lie below the table top: the joints could go there, the table is in
        the way. Turn the turntable $q_1$ all the way round and
        the ring sweeps a thick shell in 3-D, the arm's workspace of lab 09.
        """),
    exercise("01a.5", """
        Stretched fully straight, the wrist would be $\\ell_2 + \\ell_3 + \\ell_4$ = 530 mm from the
        shoulder; folded flat, $|\\ell_2 - (\\ell_3 + \\ell_4)|$ = 30 mm. Why are the ring's edges
        at about 523 mm and 138 mm instead? Which limit is responsible for each?
        """, """
        Use `wrist_2link(0, q3)` at the two ends of the elbow's range. What angle would $q_3$
        need for 530 mm, and for 30 mm?
        """),
    section("going-further", "7. Why the kit's chain gives these formulas", """
        The kit builds the arm as a chain of rotations (the MEIOSIS design report, section 5.2):
        $T_1 = R_z(q_1)$, $T_2 = T_1 R_x(q_2)$, $T_3 = T_2 R_x(q_3)$, and the links are vectors in
        their joint's frame: $[0, 0, \\ell_b]$ and $[0, 0, \\ell_1]$ up to the shoulder, then
        $[0, \\ell_2, 0]$ and $[0, \\ell_3, 0]$, $[0, \\ell_4, 0]$ along $y$. So

        $$r_\\text{elbow} = r_\\text{shoulder} + T_2\\,[0, \\ell_2, 0], \\qquad
          r_\\text{wrist} = r_\\text{elbow} + T_3\\,[0, \\ell_3 + \\ell_4, 0].$$

        A rotation about $x$ turns the forward unit vector $\\hat y$ within the $y$-$z$ plane:
        $R_x(\\theta)\\,[0, 1, 0] = [0, \\cos\\theta, \\sin\\theta]$, and two turns about the same
        axis add, $R_x(q_2)R_x(q_3) = R_x(q_2 + q_3)$. With $q_1 = 0$ that is exactly the two-link
        formula of section 5, with forward $= y$ and up $= z$; $R_z(q_1)$ only turns that plane
        about the vertical. Both facts, checked:
        """),
    code("""
        a, b = rng.uniform(-np.pi, np.pi, size=(2, 100))
        print("Rx(a) y = (0, cos a, sin a):",
              np.allclose(ml.rotx(a) @ [0, 1, 0], np.stack([0 * a, np.cos(a), np.sin(a)], axis=-1)))
        print("Rx(a) Rx(b) = Rx(a + b):", np.allclose(ml.rotx(a) @ ml.rotx(b), ml.rotx(a + b)))
        """, check=True),
    section("core", "Summary", """
        * On a circle of radius $r$, the point at angle $\\theta$ is $(r\\cos\\theta, r\\sin\\theta)$,
          for every angle; negative angles go clockwise.
        * $360° = 2\\pi$ rad; an angle in radians times the radius is the arc length. The kit's
          functions take radians.
        * Seen from the side, the shoulder $q_2$ and elbow $q_3$ are a two-link arm: upper arm
          250 mm at $q_2$ from the horizontal, forearm 280 mm at $q_2 + q_3$.
        * Forward kinematics by trigonometry matches `ml.fk` to within $10^{-9}$ mm.
        * The wrist reaches a ring 138 to 523 mm from the shoulder; the elbow's limits make its
          edges.

        Next: lab 03a turns the question around: given a point, which angles reach it?
        """),
]

KEY = Key(TITLE, SETUP + """

    def wrist_2link(q2_deg, q3_deg):
        a, b = np.radians(q2_deg), np.radians(np.add(q2_deg, q3_deg))
        elbow = np.stack([upper_mm * np.cos(a), upper_mm * np.sin(a)], axis=-1)
        return elbow, elbow + np.stack([fore_mm * np.cos(b), fore_mm * np.sin(b)], axis=-1)
    """)
KEY.answer("01a.1", "120°: cos -, sin +. 210°: cos -, sin -.", """
    c120, s120 = np.cos(np.radians(120)), np.sin(np.radians(120))
    c210, s210 = np.cos(np.radians(210)), np.sin(np.radians(210))
    print(f"120: cos {c120:.3f}, sin {s120:.3f};  210: cos {c210:.3f}, sin {s210:.3f}")
    assert c120 < 0 < s120 and c210 < 0 and s210 < 0
    assert np.isclose(c120, -0.5) and np.isclose(s210, -0.5)
    """)
KEY.answer("01a.2", """
    s = 582.5 mm x 0.1 = 58.25 mm; 0.1 rad = 5.73°. The straight distance between the two tool
    points is a chord, a hair shorter than the arc: 2 r sin(θ/2) = 58.23 mm.
    """, """
    arc_mm = 582.5 * 0.1
    p0, _ = ml.fk(np.zeros(6))
    p1, _ = ml.fk(np.array([0, 0.1, 0, 0, 0, 0]))
    chord_mm = np.linalg.norm(p1 - p0) * 1000
    print(f"arc {arc_mm:.2f} mm, chord {chord_mm:.2f} mm, turn {np.degrees(0.1):.2f} deg")
    assert np.isclose(chord_mm, 2 * 582.5 * np.sin(0.05), atol=1e-6)
    assert 0 < arc_mm - chord_mm < 0.1
    """)
KEY.answer("01a.3", """
    The upper arm goes 250 mm up, the forearm 280 mm forward: the wrist centre is 280 mm forward
    and 220.8 + 250 = 470.8 mm above the table.
    """, """
    _, w = wrist_2link(90, -90)
    p, _ = ml.fk(np.radians([0, 90, -90, 0, -45, 0]), tool=[0, -L["l5"], 0])
    print("2-link:", w.round(3), " ml.fk [mm]:", (p * 1000).round(3))
    assert np.allclose(w, [280, 250], atol=1e-9)
    assert np.allclose(p * 1000, [0, 280, 470.8], atol=1e-9)
    """)
KEY.answer("01a.4", """
    The farthest is with the elbow as straight as allowed, $q_3 = -19.3°$. Then the wrist is at the
    shoulder's height when $\\ell_2 \\sin q_2 = -(\\ell_3 + \\ell_4) \\sin(q_2 + q_3)$; solving numerically
    (or by sliding) gives $q_2 \\approx 10.2°$, about 522.5 mm forward. (Lab 03a gives a formula.)
    """, """
    q3 = q3_max
    q2_grid = np.linspace(0, 30, 300001)
    _, w = wrist_2link(q2_grid, q3)
    k = np.argmin(np.abs(w[:, 1]))
    q2 = q2_grid[k]
    print(f"q2 = {q2:.2f} deg, q3 = {q3:.1f} deg -> wrist {w[k].round(2)} mm")
    assert abs(w[k, 1]) < 0.01 and q2_min <= q2 <= q2_max
    assert np.isclose(w[k, 0], np.sqrt(upper_mm**2 + fore_mm**2 + 2 * upper_mm * fore_mm * np.cos(np.radians(q3))), atol=0.01)
    """)
KEY.answer("01a.5", """
    530 mm needs $q_3 = 0$ (a straight elbow), 30 mm needs $q_3 = \\pm 180°$ (folded flat); the
    elbow's limits stop it at $-19.3°$ and $-150.6°$, which give 522.5 mm and 137.6 mm.
    """, """
    _, w_straight = wrist_2link(0, q3_max)
    _, w_folded = wrist_2link(0, q3_min)
    far, near = np.hypot(*w_straight), np.hypot(*w_folded)
    print(f"outer edge {far:.1f} mm (q3 = {q3_max:.1f}), inner edge {near:.1f} mm (q3 = {q3_min:.1f})")
    assert np.isclose(np.hypot(*wrist_2link(0, 0)[1]), 530) and np.isclose(np.hypot(*wrist_2link(0, 180)[1]), 30)
    q3s = np.linspace(q3_min, q3_max, 2001)
    d = np.hypot(*wrist_2link(37.0, q3s)[1].T)        # any shoulder angle: the same distances
    assert np.isclose(d.max(), far) and np.isclose(d.min(), near)
    """)
