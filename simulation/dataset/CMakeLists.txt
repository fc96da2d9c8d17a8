# Owned by the dataset work; see CONTRIBUTING.md.
