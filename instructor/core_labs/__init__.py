"""Sources of the core-track labs 00a, 01a, 03a and 13a and of their answer keys.

``python -m instructor.core_labs.build`` writes ``notebooks/<stem>.ipynb`` and
``instructor/answer_keys/<stem>.ipynb`` from these modules, runs each lab once to store the text
output of its ``# NBVAL_CHECK_OUTPUT`` cells, and clears every other output.
"""
