# Reference answers of assignments/equations_of_motion.ipynb, one block per answer cell.
# %% answer
def potential_energy(q):
    r, T = ml.fk_frames(q)
    U = 0.0
    for i in range(6):
        origin = r[min(i, 4)]  # link 6 turns about the wrist centre r5, like link 5
        U += mass[i] * g * (origin + T[i] @ com[i])[2]
    return U
# %% answer
def gravity_torque(q):
    h = 1e-6
    return np.array([(potential_energy(q + h * e) - potential_energy(q - h * e)) / (2 * h) for e in np.eye(6)])
# %% answer
def wrist_inertia(q):
    def S(v):
        return np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])
    J5 = inertia[4] - mass[4] * S(com[4]) @ S(com[4])
    J6 = inertia[5] - mass[5] * S(com[5]) @ S(com[5])
    R6 = ml.roty(q[5])
    return armature[4] + J5[0, 0] + (R6 @ J6 @ R6.T)[0, 0]
# %% answer
def kinetic_energy(q, qd):
    return 0.5 * qd @ dyn.H(q) @ qd
# %% answer
def holding_torque(q, payload):
    J = ml.jacobian(q)
    return gravity_torque(q) + J[:3].T @ [0, 0, payload * g]
