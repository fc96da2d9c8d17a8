# planner component (filled in by its issue)
