# Owned by the oracle work; see CONTRIBUTING.md.
