# Owned by the ground_truth work; see CONTRIBUTING.md.
