"""Reusable numerical studies behind the examples and the documentation."""
