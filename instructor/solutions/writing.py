# Reference answers of assignments/writing.ipynb, one block per answer cell.
# %% answer
def place_on_sheet(points, height, origin, z):
    xy = np.asarray(points) * height + origin
    return np.column_stack([xy, np.full(len(xy), z)])
# %% answer
def azimuth(p):
    return np.arctan2(-p[0], p[1])
# %% answer
def marker_orientation(p):
    return ml.rotz(azimuth(p)) @ ml.rotx(-np.pi / 2)
# %% answer
def tool_point(tip, R):
    return tip - R @ tip_offset
# %% answer
def stroke_time(points, speed):
    return np.sum(np.linalg.norm(np.diff(points, axis=0), axis=1)) / speed
