# Reference answers of assignments/two_link_ik.ipynb, one block per answer cell.
# %% answer
def can_reach(x, y, a, b):
    d = np.hypot(x, y)
    return bool(abs(a - b) <= d <= a + b)
# %% answer
def two_link_ik(x, y, a, b):
    cos_e = (x**2 + y**2 - a**2 - b**2) / (2 * a * b)
    answers = []
    for e in (np.arccos(cos_e), -np.arccos(cos_e)):
        s = np.arctan2(y, x) - np.arctan2(b * np.sin(e), a + b * np.cos(e))
        answers.append(np.degrees([s, e]))
    return np.array(answers)
# %% answer
def shoulder_elbow(reach, height):
    answers = two_link_ik(reach, height - shoulder_height, upper_arm, forearm)
    return answers[np.argmin(answers[:, 1])]  # the kit's elbow: q3 < 0
