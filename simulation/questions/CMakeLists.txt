# Owned by the questions work; see CONTRIBUTING.md.
