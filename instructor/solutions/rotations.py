# Reference answers of assignments/rotations.ipynb, one block per answer cell.
# %% answer
def rotx(angle):
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
# %% answer
def roty(angle):
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
# %% answer
def rotz(angle):
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])
# %% answer
def rpy_to_matrix(roll, pitch, yaw):
    return rotz(yaw) @ roty(pitch) @ rotx(roll)
# %% answer
def matrix_to_rpy(R):
    pitch = np.arctan2(-R[2, 0], np.hypot(R[0, 0], R[1, 0]))
    return np.array([np.arctan2(R[2, 1], R[2, 2]), pitch, np.arctan2(R[1, 0], R[0, 0])])
# %% answer
def eigen_angle(R_a, R_b):
    D = R_a.T @ R_b
    return np.arccos(np.clip((np.trace(D) - 1) / 2, -1.0, 1.0))
