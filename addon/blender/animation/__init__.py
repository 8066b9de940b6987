"""Reading and writing animation: actions and F-curves, the depsgraph, the target, the twin marker."""
