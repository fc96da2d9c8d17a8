# perception component (filled in by its issue)
