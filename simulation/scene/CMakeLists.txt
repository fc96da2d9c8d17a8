# Owned by the scene work; see CONTRIBUTING.md.
