"""Lab 13a: Challenges for the end of the core track, and its answer key."""

from .cells import Key, code, exercise, info, md, section

STEM = "13a_challenges"
TITLE = "Lab 13a: Challenges"

SETUP = """
    import os

    import numpy as np
    import matplotlib.pyplot as plt

    import meiosis_lab as ml
    from meiosis_lab.marker import write_sim

    pp = ml.marker.pick_place
    # under test (CI, or nbval, which runs inside pytest) the long runs are shortened
    QUICK = bool(os.environ.get("CI") or os.environ.get("PYTEST_CURRENT_TEST"))


    def circle_poses(centre_mm, radius_mm, height_mm, n):
        # n + 1 pose vectors around a circle (the last one closes it), the gripper pointing down
        poses = []
        for k in range(n + 1):
            angle = 2 * np.pi * k / n
            x = centre_mm[0] + radius_mm * np.cos(angle)
            y = centre_mm[1] + radius_mm * np.sin(angle)
            poses.append([x, y, height_mm, -90, 0, 0])
        return poses


    def draw_circle(poses, speed=0.5):
        # move the simulated arm through the poses; the tool point [mm] at every step while drawing
        arm = ml.SimArm(compensation="offset", speed=speed, settle=1.0)
        arm.move_to(poses[0])                  # go to the start and let the arm settle there
        start, arm.settle = len(arm.record.time), 0.1
        for pose in poses[1:]:
            arm.move_to(pose)
        _, q, _ = arm.record.arrays()
        return ml.fk(q[start:])[0] * 1000


    def circle_score(tool_mm, centre_mm, radius_mm, height_mm):
        # distance [mm] of each tool point from the circle: sideways from the rim, and up or down
        sideways = np.hypot(tool_mm[:, 0] - centre_mm[0], tool_mm[:, 1] - centre_mm[1]) - radius_mm
        return np.hypot(sideways, tool_mm[:, 2] - height_mm)


    def landing(arm, cup):
        # how far [mm] the marker stands from the cup's centre, and its tilt from upright [deg]
        marker, target = arm.data.body("marker"), arm.data.body(cup)
        tilt = np.degrees(np.arccos(np.clip(marker.xmat[8], -1.0, 1.0)))
        return np.linalg.norm(marker.xpos[:2] - target.xpos[:2]) * 1000, tilt
    """

LAB = [
    info(TITLE, "core", "labs 00a, 01a and 03a; the core sections of lab 11 (writing) and lab 12 "
         "(pick and place).", 2, """
        Three challenges to finish the core track. Each one is scored with the kit's own
        measures, taken from the simulated arm, not from the plan: the arm really moved, and the
        score says how well. **Lower scores are better.** Run a challenge as it is first, then
        change the code in the cells marked *your turn* and beat the score. For a class
        competition, teams hand in their three scores (section 5).

        **Learning goals.** By the end of this lab you can

        1. draw a circle with `move_to` and cos/sin, and say why more points draw a better one;
        2. write your initials with the simulated marker and read the ink error in mm;
        3. carry the marker to the holder and back, and read the landing distance;
        4. explain each score by what the arm and its servos did.
        """),
    code(SETUP),
    section("core", "1. The rules", """
        * **Circle:** the tool's distance from the circle, in mm, at every simulated step (every
          2 ms) while it draws: sideways from the rim and up or down from the circle's height.
          Score: the mean distance; the worst one is shown too.
        * **Initials:** the kit's simulated writing (lab 11) records where the nib touched the
          paper. Score: the mean distance of the ink from your letters' strokes, in mm, and how
          much of the strokes got ink within 2 mm (higher is better there).
        * **Marker:** carry the marker from its stand to the holder, then back (lab 12). Score:
          the two landing distances from the cups' centres, in mm, added; a marker that falls
          over (tilted more than 10 degrees) scores 100 mm.
        """),
    section("core", "2. Challenge 1: draw a circle", """
        A point on a circle of radius $r$ around $(x_0, y_0)$ is
        $(x_0 + r\\cos\\theta,\\ y_0 + r\\sin\\theta)$ (lab 01a). `circle_poses` in the first cell
        makes `n` such points, turns each into a pose vector with the gripper pointing down, and
        `draw_circle` sends the simulated arm to them one by one with `move_to`.

        **Predict, then observe.** With only 8 points, what shape will the tool draw: a circle,
        an octagon, or something else?
        """),
    code("""
        # your turn: change the circle and the number of points
        centre_mm, radius_mm, height_mm, n = (0, 300), 60, 100, 8

        tool = draw_circle(circle_poses(centre_mm, radius_mm, height_mm, n))
        miss = circle_score(tool, centre_mm, radius_mm, height_mm)

        angle = np.radians(np.linspace(0, 360, 361))
        fig, (top, side) = plt.subplots(1, 2, figsize=(10, 4))
        top.plot(centre_mm[0] + radius_mm * np.cos(angle), centre_mm[1] + radius_mm * np.sin(angle),
                 color="0.7", lw=4, label="the circle")
        top.plot(tool[:, 0], tool[:, 1], color="#2659a0", label="the tool")
        top.set(aspect="equal", xlabel="x [mm]", ylabel="y [mm]", title="from above")
        top.legend(fontsize=8)
        side.plot(np.arange(len(miss)) * 0.002, miss)
        side.set(xlabel="time [s]", ylabel="distance from the circle [mm]")
        plt.show()
        """),
    code("""
        print(f"circle with {n} points: score {miss.mean():.1f} mm (mean), worst {miss.max():.1f} mm")
        """, check=True),
    md("""
        Between two points `move_to` does not draw a straight line: it turns every joint
        smoothly from one set of angles to the next, and the tool swings along a curve. Each move
        also starts and stops, and the servos overshoot a little (look at the bumps in the right
        plot). More points make shorter moves, closer to the circle.
        """),
    code("""
        counts = (8, 32) if QUICK else (8, 16, 32, 64)
        scores = [circle_score(draw_circle(circle_poses(centre_mm, radius_mm, height_mm, k)),
                               centre_mm, radius_mm, height_mm).mean() for k in counts]
        fig, ax = plt.subplots(figsize=(5, 3))
        ax.plot(counts, scores, "o-")
        ax.set(xlabel="number of points n", ylabel="score [mm]", ylim=(0, None))
        plt.show()
        """),
    exercise("13a.1", """
        Find a number of points `n` that scores below 1.5 mm for the circle of radius 60 mm. Does
        doubling `n` again still help much? Why not?
        """, """
        Try `n = 32` and `n = 64`. With many points, what is left is the servos' own error: they
        stop a little short and overshoot at each start and stop (lab 08).
        """),
    exercise("13a.2", """
        Keep the centre at `(0, 300)` and the height at 100 mm. What is the largest radius, in
        whole millimetres, for which every point of the circle can be reached? Which joint stops
        a bigger circle, and where on the circle?
        """, """
        Check the poses with `ml.ik(*ml.vector_to_pose(pose))` inside a `try` / `except
        ml.MeiosisError` before drawing. Read the error: it names the joint. Try radii between
        100 and 250 mm; halve the gap between a radius that works and one that does not.
        """),
    section("core", "3. Challenge 2: write your initials", """
        `ml.marker.writing.plan_writing` turns text into pen strokes on the sheet and joint angles that
        follow them (lab 11); `write_sim.simulate_writing` writes them in MuJoCo with the marker in
        the gripper and records the ink. **Predict:** will the ink be within 1 mm of the letters on
        average?
        """),
    code("""
        # your turn: your initials, and the letter height [m]
        INITIALS, height = "AB", 0.03

        text = INITIALS[:1] if QUICK else INITIALS     # under test: the first letter only
        plan = ml.marker.writing.plan_writing(text, height=height, press=0.002)
        result = write_sim.simulate_writing(plan, ml.SimArm(compensation="feedforward", settle=0.2))
        ax = write_sim.plot_ink(result)
        ax.figure.set_size_inches(8, 3.5)
        ax.figure.tight_layout()
        plt.show()
        """),
    code("""
        covered = np.mean(result.missed < 2.0)
        print(f"{text}: ink error {result.ink_error.mean():.2f} mm (mean), worst {result.ink_error.max():.1f} mm; "
              f"{covered:.0%} of the strokes inked within 2 mm")
        """),
    code("""
        print("ink within 1 mm of the letters on average:", bool(result.ink_error.mean() < 1.0))
        print("90% or more of the strokes inked within 2 mm:", bool(covered >= 0.9))
        """, check=True),
    exercise("13a.3", """
        Write your initials half as tall (`height = 0.015`). Predict first: does the score get
        better or worse? Compare both the mean ink error and the share of the strokes inked within
        2 mm, and explain the difference.
        """, """
        The nib is a 5 mm wide chisel and the servos lag a little at each corner. Which matters
        more when the letters are small?
        """),
    section("core", "4. Challenge 3: the marker there and back", """
        `pp.plan_pick_place` plans the trip from the stand to the holder (lab 12);
        `pp.run_plan` drives the arm. To carry it back we swap the grasp and the place points.
        **Predict:** will the marker land within 5 mm of the cup's centre both times?
        """),
    code("""
        # your turn: the arm's speed (a fraction of the servos' top speed, at most 1)
        speed = 0.5

        arm = ml.SimArm(compensation="offset", speed=speed, record=False)
        stand_point, holder_point = pp.scene_places()
        pp.run_plan(arm, pp.plan_pick_place(arm.q))                       # stand -> holder
        there = landing(arm, "holder")
        pp.run_plan(arm, pp.plan_pick_place(arm.q, grasp=holder_point, place=stand_point))
        back = landing(arm, "stand")                                      # holder -> stand
        """),
    code("""
        def marker_score(*landings):
            return sum(100.0 if tilt > 10 else distance for distance, tilt in landings)

        for name, (distance, tilt) in (("in the holder", there), ("back in the stand", back)):
            print(f"{name}: {distance:.1f} mm from the centre, tilted {tilt:.0f} deg")
        print(f"marker score: {marker_score(there, back):.1f} mm")
        """),
    code("""
        # the same landings as yes/no facts (a marker is set down by contact, so the tenths of a
        # millimetre above change a little from run to run; these do not)
        for name, (distance, tilt) in (("in the holder", there), ("back in the stand", back)):
            print(f"{name}: within 3 mm of the centre: {distance < 3}, standing upright: {tilt < 10}")
        """, check=True),
    exercise("13a.4", """
        Make the arm twice as fast (`speed = 1.0`). Predict, then run: what happens to the marker,
        and to the score? Use the landing numbers to explain what you see.
        """, """
        A fast arm could arrive still swinging. Does the arm wait until it is still before the
        gripper opens? Look at the distance and the tilt of the marker at both speeds.
        """),
    section("core", "5. Your scorecard", """
        The three scores together. For a competition: the lowest sum of ranks wins, or give a
        prize per challenge. Keep the rules of section 1: the scores must come from these cells,
        run from the top.
        """),
    code("""
        print(f"circle   ({n} points, r = {radius_mm} mm): {miss.mean():6.1f} mm")
        print(f"initials ({text}, {height * 1000:.0f} mm):       {result.ink_error.mean():6.1f} mm, "
              f"{np.mean(result.missed < 2.0):.0%} inked")
        print(f"marker   (speed {speed}):             {marker_score(there, back):6.1f} mm")
        """),
    section("core", "Summary", """
        * `move_to` and cos/sin draw a circle; the score falls as the points get closer, down to
          the servos' own error of about a millimetre.
        * The simulated ink lands within about half a millimetre of the letters on average;
          smaller letters leave parts of the strokes uninked.
        * The pick and place lands the marker within a millimetre of the cup's centre, there and
          back, at half speed and at full speed.
        * Every score is measured from the simulated arm, the way you would measure the real one.
        """),
]

KEY = Key(TITLE, SETUP)
KEY.answer("13a.1", """
    n = 8 scores about 1 mm, n = 32 about 0.5 mm and n = 64 about the same: the polygon's corners
    cut the circle less as the points get closer, and what is left is the servos' own error at
    every start and stop, which the arm keeps under a millimetre (it waits until it is still).
    """, """
    centre_mm, radius_mm, height_mm = (0, 300), 60, 100
    score = {k: circle_score(draw_circle(circle_poses(centre_mm, radius_mm, height_mm, k)),
                             centre_mm, radius_mm, height_mm).mean() for k in (8, 32, 64)}
    print({k: round(v, 2) for k, v in score.items()})
    assert score[32] < 1.0 and score[32] < score[8]
    assert abs(score[64] - score[32]) < 0.5
    """)
KEY.answer("13a.2", """
    Halving the gap between a radius that works (100 mm) and one that does not (250 mm) finds
    the largest whole radius, between 155 and 160 mm. A bigger circle fails near the base, a
    little to the side of straight ahead: with the gripper pointing down and its jaws kept along
    x, the wrist q5 would have to straighten past its limit of −1.6°.
    """, """
    def reachable(radius_mm):
        try:
            for pose in circle_poses((0, 300), radius_mm, 100, 360):
                ml.ik(*ml.vector_to_pose(pose))
            return True, ""
        except ml.MeiosisError as error:
            return False, str(error)

    works, fails = 100, 250
    assert reachable(works)[0] and not reachable(fails)[0]
    while fails - works > 1:
        middle = (works + fails) // 2
        works, fails = (middle, fails) if reachable(middle)[0] else (works, middle)
    why = reachable(fails)[1]
    print(f"largest radius {works} mm; at {fails} mm: {why[:110]}")
    assert 155 <= works < 160 and "q5" in why
    assert all(reachable(r)[0] for r in (120, 140, works))
    """)
KEY.answer("13a.3", """
    Half-size letters keep about the same mean ink error (the servos' error does not shrink with
    the letters), but less of the strokes gets ink within 2 mm: in small letters the lag at each
    corner is a larger part of every stroke.
    """, """
    def write(initials, height):
        plan = ml.marker.writing.plan_writing(initials, height=height, press=0.002)
        result = write_sim.simulate_writing(plan, ml.SimArm(compensation="feedforward", settle=0.2))
        return result.ink_error.mean(), np.mean(result.missed < 2.0)

    big, small = write("AB", 0.03), write("AB", 0.015)
    print(f"30 mm: {big[0]:.2f} mm, {big[1]:.0%} inked; 15 mm: {small[0]:.2f} mm, {small[1]:.0%} inked")
    assert small[1] < big[1]
    assert abs(small[0] - big[0]) < 0.5
    """)
KEY.answer("13a.4", """
    Both speeds land the marker within a millimetre, there and back, upright: every move ends
    only when the arm is still (the arm's arrival rule), and the moves are timed so that joint 1
    does not ring, so the arm does not arrive at the stand still swinging. Going faster only
    shortens the travel between the waypoints.
    """, """
    def there_and_back(speed):
        arm = ml.SimArm(compensation="offset", speed=speed, record=False)
        stand_point, holder_point = pp.scene_places()
        pp.run_plan(arm, pp.plan_pick_place(arm.q))
        there = landing(arm, "holder")
        pp.run_plan(arm, pp.plan_pick_place(arm.q, grasp=holder_point, place=stand_point))
        return there, landing(arm, "stand")

    calm, fast = there_and_back(0.5), there_and_back(1.0)
    print("speed 0.5:", np.round(calm, 1).tolist(), " speed 1.0:", np.round(fast, 1).tolist())
    assert all(distance < 5 and tilt < 10 for distance, tilt in calm)
    assert all(distance < 5 and tilt < 10 for distance, tilt in fast)
    """)
