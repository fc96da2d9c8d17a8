# Owned by the catalogue work; see CONTRIBUTING.md.
