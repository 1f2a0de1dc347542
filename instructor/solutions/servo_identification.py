# Reference answers of assignments/servo_identification.ipynb, one block per answer cell.
# %% answer
def percent_overshoot(t, position):
    n_tail = max(3, int(0.1 * len(position)))
    start, final = position[0], np.mean(position[-n_tail:])
    return 100 * (np.max(position) - final) / (final - start)
# %% answer
def zeta_from_overshoot(percent):
    x = np.log(percent / 100)
    return -x / np.sqrt(np.pi**2 + x**2)
# %% answer
def natural_frequency(peak_time, zeta):
    return np.pi / (peak_time * np.sqrt(1 - zeta**2))
# %% answer
def alpha_beta(zeta, wn):
    return np.array([2 * zeta * wn, wn**2])
# %% answer
def identify_servo(loads, pairs):
    A, y = [], []
    for (alpha, beta), J in zip(pairs, loads):
        A += [[-alpha, 1, 0], [-beta, 0, 1]]
        y += [alpha * J, beta * J]
    return np.linalg.lstsq(np.array(A), np.array(y), rcond=None)[0]
