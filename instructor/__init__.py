"""What the instructor keeps and the students never get: reference solutions and answer keys.

``meiosis-lab handout`` leaves this folder out of what it writes for students.
"""
