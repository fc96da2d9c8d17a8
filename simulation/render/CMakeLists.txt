# Owned by the render work; see CONTRIBUTING.md.
