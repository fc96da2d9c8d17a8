# Owned by the physics work; see CONTRIBUTING.md.
