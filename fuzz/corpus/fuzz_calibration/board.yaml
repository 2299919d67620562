# The simulator's hand-eye target (sim/scenarios/calibration_tag_board_eye_in_hand.yaml):
# 5 rows x 7 columns of tag36h11, 40 mm tags (outer edge of the black border), 12 mm gaps,
# ids 0-34 from the bottom-left tag, row by row.
family: tag36h11
rows: 5
cols: 7
tag_size: 0.04
spacing: 0.012
first_id: 0
