# qa component (filled in by its issue)
