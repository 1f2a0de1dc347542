# Reference answers of assignments/pose_vectors.ipynb, one block per answer cell.
# %% answer
def split_pose(v):
    v = np.asarray(v, dtype=float)
    return v[:3] / 1000, np.radians(v[3:])
# %% answer
def pose_down_at(x, y, z):
    yaw = np.degrees(np.arctan2(-x, y))
    return np.array([x, y, z, -90.0, 0.0, yaw])
# %% answer
def pose_of(q):
    p, R = ml.fk(np.radians(q))
    return np.concatenate([p * 1000, np.degrees(ml.matrix_to_rpy(R))])
