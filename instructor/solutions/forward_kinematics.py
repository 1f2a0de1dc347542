# Reference answers of assignments/forward_kinematics.ipynb, one block per answer cell.
# %% answer
def tool_orientation(q):
    q1, q2, q3, q4, q5, q6 = q
    return ml.rotz(q1) @ ml.rotx(q2) @ ml.rotx(q3) @ ml.roty(q4) @ ml.rotx(q5) @ ml.roty(q6)
# %% answer
def wrist_centre(q):
    q1, q2, q3, q4, q5, q6 = q
    T2 = ml.rotz(q1) @ ml.rotx(q2)
    T3 = T2 @ ml.rotx(q3)
    r2 = np.array([0, 0, L["lb"] + L["l1"]])
    return r2 + T2 @ [0, L["l2"], 0] + T3 @ [0, L["l3"] + L["l4"], 0]
# %% answer
def fk(q):
    R = tool_orientation(q)
    return wrist_centre(q) + R @ [0, L["l5"], 0], R
