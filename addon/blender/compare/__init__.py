"""Compare: twins that differ only in rotation interpolation, and their figures."""
