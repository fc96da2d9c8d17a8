# Owned by the world work; see CONTRIBUTING.md.
