"""Operators: thin adapters that read properties, call the library and report."""
