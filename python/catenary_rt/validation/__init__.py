"""Validation against published references (EN 50318)."""
