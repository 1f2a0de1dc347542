"""Lab 00a: Python and Jupyter for this course (core track), and its answer key."""

from .cells import Key, code, exercise, info, md, section

STEM = "00a_python_and_jupyter"
TITLE = "Lab 00a: Python and Jupyter for this course"

LAB = [
    info(TITLE, "core", "none. This lab is for students who have never written code. Lab 00 "
         "(Welcome) may come before or after it.", 2, """
        This notebook is a page of text and small programs. Each grey box is a **cell** of Python
        code. Click a cell and press **Shift + Enter** to run it; what it prints appears under it.

        **Learning goals.** By the end of this lab you can

        1. run cells, store numbers in variables and print them;
        2. keep several numbers in a list and pick one out (counting from 0!);
        3. write a small function and repeat work with a loop;
        4. do arithmetic on a whole numpy array at once and draw a plot;
        5. move the simulated MEIOSIS arm with one function call;
        6. read an error message from the bottom up and fix the cause.
        """),
    section("core", "1. Run your first cell", """
        **Predict, then observe.** Before you run the cell below, write down what you think it
        will show. Then press Shift + Enter.
        """),
    code("""
        print("Hello, MEIOSIS!")
        print(2 + 3)
        print("2 + 3")
        """),
    md("""
        The first line prints text: anything between quotes is text, a *string*. The second prints
        a number, the result of `2 + 3`. The third prints the text `2 + 3`, because it is in
        quotes. Python runs the lines from top to bottom. A line that starts with `#` is a
        *comment*: Python skips it; it is there for people.
        """),
    section("core", "2. Variables: names for numbers", """
        `=` stores a value under a name. Later lines use the name instead of the number.
        The arm's shoulder angle, for example:
        """),
    code("""
        shoulder_deg = 45          # an angle in degrees
        upper_arm_mm = 250         # a length in millimetres
        print("shoulder:", shoulder_deg, "degrees")
        print("twice the upper arm:", 2 * upper_arm_mm, "mm")
        """),
    md("""
        Good names say what the number is *and its unit*: `shoulder_deg`, `upper_arm_mm`. The arm's
        library works in radians and metres; people think in degrees and millimetres. Names with
        units keep the two apart.

        An *f-string* (an `f` before the quotes) puts variables inside a text: `{shoulder_deg}`
        is replaced by its value.
        """),
    code("""
        print(f"The shoulder is at {shoulder_deg} degrees.")
        """),
    exercise("00a.1", """
        Make a variable `elbow_deg` holding `-60`. Print one line that says
        `shoulder 45 deg, elbow -60 deg, sum -15 deg`, computing the sum from the two variables.
        """, """
        Use an f-string: `print(f"shoulder {shoulder_deg} deg, ...")`. Inside the braces you may
        write a calculation, such as `{shoulder_deg + elbow_deg}`.
        """),
    section("core", "3. Lists: several numbers in order", """
        The arm has six joints, so its position is six angles. A **list** keeps them in order,
        between square brackets. `len` counts the items.
        """),
    code("""
        angles_deg = [0, 60, -100, 0, -50, 0]   # joints 1 to 6
        print(angles_deg)
        print("how many:", len(angles_deg))
        """),
    md("""
        **Predict, then observe.** `angles_deg[1]` picks one item. Which one: the first (0) or the
        second (60)? Run it and see.
        """),
    code("""
        print(angles_deg[1])
        print("joint 1 is item", 0, "->", angles_deg[0])
        print("the last item:", angles_deg[-1])
        """),
    md("""
        Python counts from **0**: item 0 is joint 1, item 1 is joint 2, and so on up to item 5 for
        joint 6. This catches everyone once. When this course writes "joint 3" or $q_3$, the code
        writes `q[2]`. `[-1]` is the last item.
        """),
    exercise("00a.2", """
        Which joint's angle is `angles_deg[2]`, and what is its value? Change the elbow (joint 3)
        in the list to `-90` with one line of code, without typing the whole list again.
        """, """
        Joint numbers start at 1, list positions at 0. You can store into one item:
        `angles_deg[k] = value`.
        """),
    section("core", "4. Functions: a calculation with a name", """
        A **function** takes inputs, computes, and `return`s an answer. Here is one that turns
        degrees into radians: a full turn is 360 degrees, or $2\\pi$ radians, so one degree is
        $\\pi / 180$ radians.
        """),
    code("""
        import math

        def to_radians(deg):
            return deg * math.pi / 180

        print(to_radians(180))
        print(to_radians(90))
        """),
    md("""
        The lines inside the function are indented by four spaces: that is how Python knows where
        the function ends. `math.pi` is $\\pi$ = 3.14159...; `import math` loads Python's maths
        toolbox.
        """),
    exercise("00a.3", """
        Write a function `to_degrees(rad)` that turns radians back into degrees. Check it:
        `to_degrees(math.pi)` must give 180, and `to_degrees(to_radians(37))` must give 37 back.
        """, """
        Undo what `to_radians` does: it multiplies by $\\pi/180$, so multiply by $180/\\pi$.
        """),
    section("core", "5. Loops: do it for every item", """
        A `for` loop runs the indented lines once for each item of a list. `range(6)` gives the
        numbers 0, 1, 2, 3, 4, 5: the positions of six items.
        """),
    code("""
        for k in range(6):
            print(f"joint {k + 1}: {angles_deg[k]} deg = {to_radians(angles_deg[k]):.3f} rad")
        """),
    md("""
        `:.3f` prints a number with 3 digits after the point. The loop variable `k` is the list
        position, so the joint's number is `k + 1`.

        The arm's links (the rigid parts between joints) have lengths stored in the arm's model
        file. `ml.load_model().lengths` reads them, in metres, into a *dictionary*: a list whose
        items have names instead of positions.
        """),
    code("""
        import meiosis_lab as ml

        lengths = ml.load_model().lengths
        for name in lengths:
            print(f"{name}: {lengths[name] * 1000:.1f} mm")
        """),
    exercise("00a.4", """
        Stretched out straight ahead, the arm reaches from its shoulder as far as the links
        `l2`, `l3`, `l4` and `l5` laid end to end. Use a loop to add them up, and print the reach
        in millimetres.
        """, """
        Start with `total = 0`, loop over the list `["l2", "l3", "l4", "l5"]`, and inside the loop
        write `total = total + lengths[name]`. The lengths are in metres.
        """),
    section("core", "6. numpy arrays: a list you can do arithmetic with", """
        **Predict, then observe.** What does `2 * [1, 2, 3]` give? And `2 * np.array([1, 2, 3])`?
        """),
    code("""
        import numpy as np

        print(2 * [1, 2, 3])
        print(2 * np.array([1, 2, 3]))
        """),
    md("""
        A list times 2 is the list twice. A **numpy array** times 2 doubles every number: numpy
        does the same arithmetic on every item at once. It also has the maths functions, such as
        `np.radians`, `np.degrees`, `np.sin` and `np.cos`, which work on a whole array too.
        """),
    code("""
        angles = np.array(angles_deg)
        print("in degrees:", angles)
        print("in radians:", np.radians(angles).round(3))
        print("largest:", angles.max(), " smallest:", angles.min())
        """),
    section("core", "7. A plot", """
        `matplotlib` draws graphs. `np.linspace(0, 360, 73)` makes 73 evenly spaced angles from 0 to
        360 degrees; we plot the sine of each one.
        """),
    code("""
        import matplotlib.pyplot as plt

        x_deg = np.linspace(0, 360, 73)
        plt.plot(x_deg, np.sin(np.radians(x_deg)), label="sin")
        plt.xlabel("angle [deg]")
        plt.ylabel("value")
        plt.legend()
        plt.show()
        """),
    exercise("00a.5", """
        Add the cosine to the same plot, with the label `cos`. Read off your plot: at which angles
        between 0 and 360 degrees is the cosine zero?
        """, """
        Add one more `plt.plot(...)` line before `plt.show()`, with `np.cos`. The cosine is zero
        where its curve crosses the horizontal axis.
        """),
    section("core", "8. Move the arm with one function call", """
        `ml.SimArm()` is the MEIOSIS arm simulated by MuJoCo, a physics engine: the servos, the
        weight of the links, the table. The options: `compensation="offset"` lets the simulated
        servos hold the arm up against gravity (lab 08 explains how), `speed=0.25` moves at a
        quarter of the servos' top speed, and `settle=1.0` waits one second after each move so the
        arm stops swinging. `arm.q` is where the joints are, in radians.
        """),
    code("""
        arm = ml.SimArm(compensation="offset", speed=0.25, settle=1.0)
        print("joints now [deg]:", np.degrees(arm.q).round(1))
        """),
    md("""
        `arm.move_joints(...)` moves all six joints at once. It wants radians, so we convert our
        degrees with `np.radians`. **Predict:** joint 1 is the turntable at the base. If we turn it
        to 30 degrees and keep the others, does the tool move up, or sideways?
        """),
    code("""
        arm.move_joints(np.radians([30, 60, -100, 0, -50, 0]))
        print("joints now [deg]:", np.degrees(arm.q).round(1))
        p, R = ml.fk(arm.q)                       # where is the tool? (metres)
        print("tool point [mm]:", (p * 1000).round(1))
        """),
    md("""
        The tool swung sideways around the base: x and y changed, the height z did not. The
        simulated servos stop less than a degree short of the goal, as real servos do.

        You can also ask for a place instead of joint angles. `arm.move_to` takes the
        **pose vector** of lab 00: `[x, y, z, roll, pitch, yaw]`, the tool's position in mm and how
        it is turned in degrees. `[0, 300, 100, -90, 0, 0]` is 300 mm in front of the base, 100 mm
        above the table, the gripper pointing straight down. The arm works out the joint angles
        by itself (you will learn how in lab 03a).
        """),
    code("""
        arm.move_to([0, 300, 100, -90, 0, 0])
        p, R = ml.fk(arm.q)
        print("tool point [mm]:", (p * 1000).round(1))
        print("the tool points", ml.orientation_words(R))
        """),
    exercise("00a.6", """
        Move the tool to 100 mm left of the middle (`x = -100`), 250 mm in front (`y = 250`) and
        150 mm above the table, pointing down. Print where the tool arrived and how many
        millimetres it is from where you asked.
        """, """
        Copy the cell above and change the numbers. The distance between two points is
        `np.linalg.norm(a - b)`; remember that `p` is in metres.
        """),
    section("core", "9. Errors: read them from the bottom", """
        Everyone's code fails sometimes. Python then prints a **traceback**: the path it took to
        the line that failed, the last call at the bottom. Read it **from the bottom up**: the
        last line names the kind of error and what went wrong; the lines above it show where.

        Here is one on purpose. There is no item 6 in a list of six (they are numbered 0 to 5).
        The `try:` / `except` lines catch the error, so that the rest of the notebook still runs;
        `traceback.print_exc()` prints what Python would have shown.
        """),
    code("""
        import traceback

        try:
            print(angles_deg[6])
        except IndexError:
            traceback.print_exc()
        """),
    md("""
        The last line, `IndexError: list index out of range`, says what: a position past the end
        of the list. The line above it, with the arrow, says where: `print(angles_deg[6])`.

        The arm's own errors say in plain words what is wrong and what to do. A very common
        mistake is to give degrees where radians belong:
        """),
    code("""
        try:
            arm.move_joints([30, 60, -100, 0, -50, 0])      # degrees, but it wants radians!
        except ml.MeiosisError as error:
            print("degrees given ->", type(error).__name__ + ":", error)
        """, check=True),
    md("""
        30 radians is 1718.87 degrees, far outside joint 1's limits, so the arm refused to move
        (and says that nothing moved). The fix is `np.radians([...])`.
        """),
    exercise("00a.7", """
        The cell below has a mistake. Run it, read the last line of the error, and fix the cell so
        it prints the six angles in radians.
        """, """
        The last line says `AttributeError: module 'numpy' has no attribute ...`: a name that
        numpy does not have. Look closely at how the function's name is spelled.
        """),
    code("""
        try:
            print(np.raidans(angles_deg))
        except AttributeError:
            traceback.print_exc()
        """),
    section("core", "Summary", """
        * A cell runs with Shift + Enter, top to bottom; `print` shows values.
        * `name = value` stores a value; good names carry their unit (`shoulder_deg`).
        * Lists count from 0: joint 1 is `q[0]`, joint 3 is `q[2]`.
        * `def` makes a function; `for k in range(6):` repeats the indented lines.
        * numpy arrays do arithmetic on every number at once; matplotlib plots them.
        * `arm.move_joints(np.radians([...]))` and `arm.move_to([x, y, z, roll, pitch, yaw])`
          move the simulated arm; the kit works in radians and metres.
        * Read an error from the bottom line up; the arm's errors say what to do.

        Next: lab 01a, angles and a two-link arm.
        """),
]

KEY = Key(TITLE, """
    import math
    import traceback

    import numpy as np

    import meiosis_lab as ml

    shoulder_deg = 45
    angles_deg = [0, 60, -100, 0, -50, 0]


    def to_radians(deg):
        return deg * math.pi / 180
    """)
KEY.answer("00a.1", "An f-string may hold a calculation inside its braces.", """
    elbow_deg = -60
    line = f"shoulder {shoulder_deg} deg, elbow {elbow_deg} deg, sum {shoulder_deg + elbow_deg} deg"
    print(line)
    assert line == "shoulder 45 deg, elbow -60 deg, sum -15 deg"
    """)
KEY.answer("00a.2", "`angles_deg[2]` is the third item: joint 3, the elbow, at -100 degrees.", """
    assert angles_deg[2] == -100
    angles_deg[2] = -90
    print(angles_deg)
    assert angles_deg == [0, 60, -90, 0, -50, 0]
    """)
KEY.answer("00a.3", "Multiply by 180/pi; going there and back gives the angle again.", """
    def to_degrees(rad):
        return rad * 180 / math.pi

    print(to_degrees(math.pi), to_degrees(to_radians(37)))
    assert math.isclose(to_degrees(math.pi), 180)
    assert math.isclose(to_degrees(to_radians(37)), 37)
    assert math.isclose(to_degrees(1.0), np.degrees(1.0))
    """)
KEY.answer("00a.4", """
    The loop adds 250 + 200 + 80 + 52.5 = 582.5 mm: the tool point at the zero pose is 582.5 mm in
    front of the shoulder (the MEIOSIS design report's zero pose).
    """, """
    lengths = ml.load_model().lengths
    total = 0
    for name in ["l2", "l3", "l4", "l5"]:
        total = total + lengths[name]
    print(f"reach: {total * 1000:.1f} mm")
    p, _ = ml.fk(np.zeros(6))                     # the zero pose: the arm stretched along +y
    assert math.isclose(total, p[1], rel_tol=1e-12)
    """)
KEY.answer("00a.5", "The cosine is zero at 90 and 270 degrees.", """
    import matplotlib.pyplot as plt

    x_deg = np.linspace(0, 360, 73)
    plt.plot(x_deg, np.sin(np.radians(x_deg)), label="sin")
    plt.plot(x_deg, np.cos(np.radians(x_deg)), label="cos")
    plt.legend()
    plt.show()
    zeros = x_deg[np.abs(np.cos(np.radians(x_deg))) < 1e-9]
    print(zeros)
    assert list(zeros) == [90.0, 270.0]
    """)
KEY.answer("00a.6", """
    The tool arrives within a millimetre or two of the target: the simulated servos stop a little
    short, as real ones do.
    """, """
    arm = ml.SimArm(compensation="offset", speed=0.25, settle=1.0)
    target_mm = np.array([-100, 250, 150])
    arm.move_to([-100, 250, 150, -90, 0, 0])
    p, R = ml.fk(arm.q)
    miss_mm = np.linalg.norm(p * 1000 - target_mm)
    print("tool point [mm]:", (p * 1000).round(1), f"- {miss_mm:.2f} mm from the target")
    assert miss_mm < 3.0
    assert np.allclose(R @ [0, 1, 0], [0, 0, -1], atol=0.02)   # the tool's y axis points down
    """)
KEY.answer("00a.7", "The function is `np.radians`: the name was misspelled (`raidans`).", """
    fixed = np.radians(angles_deg)
    print(fixed)
    assert np.allclose(fixed, [to_radians(a) for a in angles_deg])
    """)
