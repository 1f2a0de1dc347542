# Reference answers of assignments/two_link_fk.ipynb, one block per answer cell.
# %% answer
def elbow_point(shoulder, a):
    s = np.radians(shoulder)
    return np.array([a * np.cos(s), a * np.sin(s)])
# %% answer
def hand_point(shoulder, elbow, a, b):
    s, e = np.radians(shoulder), np.radians(elbow)
    return elbow_point(shoulder, a) + np.array([b * np.cos(s + e), b * np.sin(s + e)])
# %% answer
def wrist_in_plane(q2, q3):
    reach, height = hand_point(q2, q3, upper_arm, forearm)
    return np.array([reach, shoulder_height + height])
# %% answer
def reach_ring(a, b):
    return np.array([abs(a - b), a + b])
