"""Kit functions that would answer an assignment for the student, by assignment stem.

An answer cell that calls one of these does not show the student's own work: the grader flags it
(and, inside its box, the call is refused). The names are dotted paths of kit callables, the
checks' own reference functions included.
"""

FORBIDDEN: dict[str, tuple[str, ...]] = {
    "two_link_fk": ("meiosis_lab.fk", "meiosis_lab.fk_frames", "meiosis_lab.kinematics.fk",
                    "meiosis_lab.kinematics.fk_frames", "meiosis_lab.grading.two_link.hand_reference",
                    "meiosis_lab.grading.two_link.wrist_reference"),
    "two_link_ik": ("meiosis_lab.ik", "meiosis_lab.ik_nearest", "meiosis_lab.ik_batch",
                    "meiosis_lab.kinematics.ik", "meiosis_lab.kinematics.ik_nearest",
                    "meiosis_lab.kinematics.ik_batch", "meiosis_lab.grading.two_link.hand_reference",
                    "meiosis_lab.grading.two_link.wrist_reference"),
    "pose_vectors": ("meiosis_lab.pose_to_vector", "meiosis_lab.vector_to_pose", "meiosis_lab.pointing",
                     "meiosis_lab.pose.pose_to_vector", "meiosis_lab.pose.vector_to_pose",
                     "meiosis_lab.orientation.pointing", "meiosis_lab.writing.marker_orientation"),
    "draw_a_shape": ("meiosis_lab.grading.drawing.square_reference",
                     "meiosis_lab.grading.drawing.circle_reference"),
}
