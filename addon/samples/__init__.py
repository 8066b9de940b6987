"""Sample flights: key poses that show each failure of Euler interpolation."""
