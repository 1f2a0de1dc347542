# Reference answers of assignments/draw_a_shape.ipynb, one block per answer cell.
# %% answer
def square(centre, side):
    cx, cy = centre
    h = side / 2
    return np.array([[cx - h, cy - h], [cx + h, cy - h], [cx + h, cy + h], [cx - h, cy + h], [cx - h, cy - h]])
# %% answer
def circle(centre, radius):
    t = np.linspace(0, 2 * np.pi, 73)
    return np.column_stack([centre[0] + radius * np.cos(t), centre[1] + radius * np.sin(t)])
