# Reference answers of assignments/inverse_kinematics.ipynb, one block per answer cell.
# %% answer
def wrist_centre_of(p, R):
    return p - L["l5"] * R[:, 1]
# %% answer
def ik(p, R):
    l2, Lf = L["l2"], L["l3"] + L["l4"]
    xc, yc, zc = wrist_centre_of(p, R) - [0, 0, L["lb"] + L["l1"]]
    D = (xc**2 + yc**2 + zc**2 - l2**2 - Lf**2) / (2 * l2 * Lf)
    if abs(D) > 1:
        return np.zeros((0, 6))
    solutions = []
    for s1, s3, s5 in itertools.product((1, -1), repeat=3):
        a1 = np.arctan2(-s1 * xc, s1 * yc)
        a3 = np.arctan2(s3 * np.sqrt(1 - D**2), D)
        a2 = np.arctan2(zc, s1 * np.hypot(xc, yc)) - np.arctan2(Lf * np.sin(a3), l2 + Lf * np.cos(a3))
        W = (ml.rotz(a1) @ ml.rotx(a2 + a3)).T @ R
        a5 = np.arctan2(s5 * np.hypot(W[0, 1], W[2, 1]), W[1, 1])
        a4 = np.arctan2(s5 * W[0, 1], s5 * W[2, 1])
        a6 = np.arctan2(s5 * W[1, 0], -s5 * W[1, 2])
        q = lo + np.mod(np.array([a1, a2, a3, a4, a5, a6]) - lo, 2 * np.pi)
        if np.all(q <= hi + 1e-9):
            solutions.append(np.minimum(q, hi))
    return np.array(solutions).reshape(-1, 6)
# %% answer
def ik_nearest(p, R, q_ref):
    solutions = ik(p, R)
    return solutions[np.argmin(np.sum((solutions - q_ref) ** 2, axis=1))]
