# graph_store component (filled in by its issue)
