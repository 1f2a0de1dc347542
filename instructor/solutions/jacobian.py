# Reference answers of assignments/jacobian.ipynb, one block per answer cell.
# %% answer
def jacobian(q):
    r, T = ml.fk_frames(q)
    p = r[5]
    axes = [T[0][:, 2], T[0][:, 0], T[1][:, 0], T[2][:, 1], T[3][:, 0], T[4][:, 1]]
    origins = [np.zeros(3), r[1], r[2], r[4], r[4], r[4]]
    return np.array([np.concatenate([np.cross(a, p - o), a]) for a, o in zip(axes, origins)]).T
# %% answer
def joint_rates(q, twist):
    return np.linalg.solve(jacobian(q), twist)
# %% answer
def manipulability(q):
    return abs(np.linalg.det(jacobian(q)))
