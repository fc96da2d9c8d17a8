# Owned by the robot work; see CONTRIBUTING.md.
